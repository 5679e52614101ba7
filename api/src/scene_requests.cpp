#include "porthos/api/scene_requests.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "porthos/api/error.hpp"

namespace porthos::api {

namespace {

std::array<double, 4> colour(const Json& value, const std::string& field) {
  auto c = numbers<4>(value, field);
  for (double x : c) {
    if (x < 0.0 || x > 1.0)
      throw Error(ErrorCode::out_of_range, field + " values must be in [0, 1]");
  }
  return c;
}

void positive(double value, const std::string& field) { require_positive(value, field, 50.0, "m"); }

ShapeSpec parse_shape(const Json& value, const std::string& field) {
  ObjectReader in(value, field);
  ShapeSpec shape;
  shape.type = in.string("type");
  if (shape.type == "box") {
    shape.size = numbers<3>(in.array("size"), in.field("size"));
    for (double x : shape.size) positive(x, in.field("size"));
  } else if (shape.type == "cylinder") {
    shape.radius = in.number("radius");
    shape.length = in.number("length");
    positive(shape.radius, in.field("radius"));
    positive(shape.length, in.field("length"));
  } else if (shape.type == "sphere") {
    shape.radius = in.number("radius");
    positive(shape.radius, in.field("radius"));
  } else {
    throw Error(ErrorCode::invalid_value, in.field("type") + " must be box, cylinder or sphere");
  }
  if (const Json* pose = in.optional_object("pose")) {
    ObjectReader p(*pose, in.field("pose"));
    shape.position = numbers<3>(p.array("position"), p.field("position"));
    if (const Json* q = p.optional_array("orientation"))
      shape.orientation = unit_quaternion(*q, p.field("orientation"));
    p.finish();
  }
  if (const Json* rgba = in.optional_array("rgba")) shape.rgba = colour(*rgba, in.field("rgba"));
  in.finish();
  return shape;
}

}  // namespace

void check_object_name(const std::string& name) {
  const bool ok =
      !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      });
  if (!ok) {
    throw Error(ErrorCode::invalid_name,
                "object names are 1-64 letters, digits, '_' or '-', got '" + name + "'");
  }
}

ObjectRequest parse_object_request(const Json& body) {
  ObjectReader in(body);
  ObjectRequest r;
  r.name = in.string("name");
  const Json* shape = in.optional_object("shape");
  const Json* shapes = in.optional_array("shapes");
  if ((shape != nullptr) == (shapes != nullptr)) {
    throw Error(ErrorCode::invalid_request, "give exactly one of 'shape' and 'shapes'");
  }
  if (shape != nullptr) r.shapes.push_back(parse_shape(*shape, "shape"));
  if (shapes != nullptr) {
    if (shapes->empty() || shapes->size() > 64) {
      throw Error(ErrorCode::out_of_range, "shapes must hold 1 to 64 shapes");
    }
    for (std::size_t i = 0; i < shapes->size(); ++i) {
      r.shapes.push_back(parse_shape((*shapes)[i], "shapes[" + std::to_string(i) + "]"));
    }
  }
  const Json& pose = in.object("pose");
  ObjectReader p(pose, "pose");
  r.position = numbers<3>(p.array("position"), "pose.position");
  if (const Json* q = p.optional_array("orientation"))
    r.orientation = unit_quaternion(*q, "pose.orientation");
  p.finish();
  r.frame = in.optional_enum<Frame>("frame").value_or(Frame::world);
  r.dynamic = in.optional_boolean("dynamic").value_or(false);
  r.mass = in.optional_number("mass").value_or(r.mass);
  if (const Json* rgba = in.optional_array("rgba")) r.rgba = colour(*rgba, "rgba");
  in.finish();
  check_object_name(r.name);
  if (!(r.mass > 0.0 && r.mass <= 100.0))
    throw Error(ErrorCode::out_of_range, "mass must be in (0, 100] kg");
  return r;
}

AttachRequest parse_attach(const Json& body) {
  ObjectReader in(body);
  AttachRequest r;
  r.object = in.string("object");
  r.link = in.optional_string("link").value_or(r.link);
  if (const Json* touch = in.optional_array("touch_links")) {
    std::vector<std::string> links;
    for (const auto& t : *touch) {
      if (!t.is_string()) throw Error(ErrorCode::invalid_type, "touch_links must be strings");
      links.push_back(t.get<std::string>());
    }
    r.touch_links = links;
  }
  in.finish();
  return r;
}

std::string parse_detach(const Json& body) {
  ObjectReader in(body);
  auto name = in.string("object");
  in.finish();
  return name;
}

}  // namespace porthos::api
