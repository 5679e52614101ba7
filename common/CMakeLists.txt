# porthos_common: what every layer shares: the error codes and Error, Result, the enums that
# cross layers. No dependency beyond the standard library.
add_library(porthos_common src/error.cpp)
target_include_directories(porthos_common PUBLIC include)
