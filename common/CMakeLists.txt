# porthos_common: what every layer shares: the error codes and Error, Result, the enums that
# cross layers, and the threads' priorities. No dependency beyond the standard library (and Linux).
add_library(porthos_common src/error.cpp src/thread_priority.cpp)
target_include_directories(porthos_common PUBLIC include)
