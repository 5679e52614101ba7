#include "world/scene_text.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "porthos/api/error.hpp"
#include "porthos/api/scene_requests.hpp"

namespace porthos::world {

namespace {

class Lines {
 public:
  explicit Lines(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
    }
  }

  // The next non-blank line (trimmed); fails at the end of the text.
  std::string next(const char* what) {
    while (index_ < lines_.size()) {
      std::string line = lines_[index_++];
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos) continue;
      const auto last = line.find_last_not_of(" \t");
      return line.substr(first, last - first + 1);
    }
    fail(std::string("unexpected end of text, expected ") + what);
  }

  // The next line as exactly `count` numbers.
  std::vector<double> numbers(std::size_t count, const char* what) {
    std::istringstream in(next(what));
    std::vector<double> values;
    for (std::string token; in >> token;) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v))
        fail(std::string("'") + token + "' is not a number in " + what);
      values.push_back(v);
    }
    if (values.size() != count) {
      fail(std::string(what) + " needs " + std::to_string(count) + " numbers, got " +
           std::to_string(values.size()));
    }
    return values;
  }

  // Peeks whether the next non-blank line holds `count` numbers.
  bool next_has_numbers(std::size_t count) {
    const std::size_t saved = index_;
    bool ok = true;
    try {
      numbers(count, "numbers");
    } catch (const Error&) {
      ok = false;
    }
    index_ = saved;
    return ok;
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw Error(ErrorCode::malformed_scene,
                ".scene line " + std::to_string(index_) + ": " + message);
  }

 private:
  std::vector<std::string> lines_;
  std::size_t index_ = 0;
};

std::array<double, 4> wxyz(const std::vector<double>& xyzw, Lines& lines) {
  const double n =
      std::sqrt(xyzw[0] * xyzw[0] + xyzw[1] * xyzw[1] + xyzw[2] * xyzw[2] + xyzw[3] * xyzw[3]);
  if (n < 1e-9) lines.fail("the orientation quaternion is zero");
  return {xyzw[3] / n, xyzw[0] / n, xyzw[1] / n, xyzw[2] / n};
}

}  // namespace

SceneText parse_scene_text(const std::string& text) {
  Lines lines(text);
  SceneText scene;
  scene.name = lines.next("the scene name");
  while (true) {
    const std::string header = lines.next("'* <object name>' or the final '.'");
    if (header == ".") break;
    if (scene.objects.size() >= kMaxSceneObjects) {
      throw Error(ErrorCode::out_of_range,
                  "a scene imports at most " + std::to_string(kMaxSceneObjects) + " objects");
    }
    if (header.rfind("* ", 0) != 0 || header.size() < 3)
      lines.fail("expected '* <object name>', got '" + header + "'");
    SceneObject object;
    object.name = header.substr(2);
    try {
      api::check_object_name(object.name);
    } catch (const Error& error) {
      lines.fail(error.what());
    }
    if (lines.next_has_numbers(3)) {  // newer format: the object's own pose
      const auto p = lines.numbers(3, "the object position");
      object.position = {p[0], p[1], p[2]};
      object.quaternion = wxyz(lines.numbers(4, "the object orientation"), lines);
    }
    const auto count_line = lines.next("the shape count");
    char* end = nullptr;
    const long count = std::strtol(count_line.c_str(), &end, 10);
    if (*end != '\0' || count < 1 || count > 64)
      lines.fail("the shape count must be 1-64, got '" + count_line + "'");
    for (long i = 0; i < count; ++i) {
      ObjectShape shape;
      const std::string type = lines.next("a shape type");
      if (type == "box") {
        const auto d = lines.numbers(3, "box dimensions");
        shape.type = ObjectShape::Type::box;
        shape.size = {d[0] / 2, d[1] / 2, d[2] / 2};
      } else if (type == "cylinder") {
        const auto d = lines.numbers(2, "cylinder radius and length");
        shape.type = ObjectShape::Type::cylinder;
        shape.size = {d[0], d[1] / 2, 0};
      } else if (type == "sphere") {
        const auto d = lines.numbers(1, "sphere radius");
        shape.type = ObjectShape::Type::sphere;
        shape.size = {d[0], 0, 0};
      } else {
        lines.fail("unsupported shape '" + type + "' (box, cylinder and sphere are)");
      }
      for (int k = 0; k < 3; ++k) {
        if (k < (shape.type == ObjectShape::Type::box        ? 3
                 : shape.type == ObjectShape::Type::cylinder ? 2
                                                             : 1) &&
            !(shape.size[k] > 0.0)) {
          lines.fail("shape dimensions must be positive");
        }
      }
      const auto p = lines.numbers(3, "the shape position");
      shape.position = {p[0], p[1], p[2]};
      shape.quaternion = wxyz(lines.numbers(4, "the shape orientation"), lines);
      const auto c = lines.numbers(4, "the shape colour");
      shape.rgba = {c[0], c[1], c[2], c[3]};
      object.shapes.push_back(shape);
    }
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

std::string write_scene_text(const std::string& name, const std::vector<SceneObject>& objects) {
  std::ostringstream out;
  out << std::setprecision(9) << name << "\n";
  for (const auto& object : objects) {
    out << "* " << object.name << "\n";
    out << object.position[0] << " " << object.position[1] << " " << object.position[2] << "\n";
    out << object.quaternion[1] << " " << object.quaternion[2] << " " << object.quaternion[3] << " "
        << object.quaternion[0] << "\n";
    out << object.shapes.size() << "\n";
    for (const auto& s : object.shapes) {
      switch (s.type) {
        case ObjectShape::Type::box:
          out << "box\n" << 2 * s.size[0] << " " << 2 * s.size[1] << " " << 2 * s.size[2] << "\n";
          break;
        case ObjectShape::Type::cylinder:
          out << "cylinder\n" << s.size[0] << " " << 2 * s.size[1] << "\n";
          break;
        case ObjectShape::Type::sphere:
          out << "sphere\n" << s.size[0] << "\n";
          break;
      }
      out << s.position[0] << " " << s.position[1] << " " << s.position[2] << "\n";
      out << s.quaternion[1] << " " << s.quaternion[2] << " " << s.quaternion[3] << " "
          << s.quaternion[0] << "\n";
      out << s.rgba[0] << " " << s.rgba[1] << " " << s.rgba[2] << " " << s.rgba[3] << "\n";
    }
  }
  out << ".\n";
  return out.str();
}

}  // namespace porthos::world
