#include "json_input.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "roam_schema/errors.hpp"

namespace roam_host {

using nlohmann::json;

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

namespace {

std::string member_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string element_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string describe_path(const std::string& path) {
  return path.empty() ? std::string("top level") : path;
}

// The 0-based offset of the opening bracket that starts nesting level `depth` (1-based), found
// by scanning brackets outside strings; the text before it was valid JSON to the parser.
std::size_t offset_of_level(std::string_view text, std::size_t depth) {
  std::size_t level = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++level == depth) return i;
    } else if ((c == ']' || c == '}') && level > 0) {
      --level;
    }
  }
  return text.size();
}

// Builds the DOM like nlohmann's own SAX DOM parser, and can name at every event the JSON path
// of the value being read. Each open container keeps only its own key or index, so memory grows
// with the depth, not its square; the path is assembled only for an error message. Nesting
// deeper than kMaxJsonDepth is an error before anything is allocated for it.
class PathTrackingDomBuilder final : public nlohmann::json_sax<json> {
 public:
  PathTrackingDomBuilder(std::string_view text, const std::string& source)
      : text_(text), source_(source) {}

  json take_result() { return std::move(root_); }

  bool null() override { return put(json(nullptr)); }
  bool boolean(bool value) override { return put(json(value)); }
  bool number_integer(number_integer_t value) override { return put(json(value)); }
  bool number_unsigned(number_unsigned_t value) override { return put(json(value)); }
  bool number_float(number_float_t value, const string_t& /*text*/) override {
    return put(json(value));
  }
  bool string(string_t& value) override { return put(json(std::move(value))); }
  bool binary(binary_t& value) override { return put(json::binary(std::move(value))); }

  bool start_object(std::size_t /*elements*/) override {
    open_container(json::object());
    return true;
  }
  bool key(string_t& name) override {
    Container& top = open_.back();
    if (top.value->contains(name)) {
      throw InputError(source_ + ": " + member_path(path_of_top(), name) + ": duplicate key");
    }
    top.pending_key = std::move(name);
    return true;
  }
  bool end_object() override {
    open_.pop_back();
    return true;
  }
  bool start_array(std::size_t /*elements*/) override {
    open_container(json::array());
    return true;
  }
  bool end_array() override {
    open_.pop_back();
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& error) override {
    // 406: a number literal that does not fit a double (1e999); the lexer read it fine, so
    // the path is known.
    if (error.id == 406) {
      throw InputError(source_ + ": " + describe_path(next_value_path()) +
                       ": must be a finite number (got " + last_token + ", " +
                       line_and_column(position) + ")");
    }
    // Syntax errors: nlohmann's text already says "parse error at line L, column C: …";
    // drop its "[json.exception.parse_error.101] " prefix.
    std::string what = error.what();
    const std::size_t bracket = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) {
      what.erase(0, bracket + 2);
    }
    throw InputError(source_ + ": " + what);
  }

 private:
  struct Container {
    json* value;
    std::string pending_key;  // objects: the key just read (of the member being read)
    std::size_t next_index;   // arrays: index of the next element
  };

  // Where a child of `c` goes: its key, or its index (the one place() just used for an open
  // child, next_index - 1, or the next one for the value being read).
  static std::string step(const std::string& parent, const Container& c, bool child_open) {
    return c.value->is_array() ? element_path(parent, child_open ? c.next_index - 1 : c.next_index)
                               : member_path(parent, c.pending_key);
  }

  // The path of the innermost open container.
  std::string path_of_top() const {
    std::string path;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i) path = step(path, open_[i], true);
    return path;
  }

  std::string next_value_path() const {
    if (open_.empty()) return std::string();
    return step(path_of_top(), open_.back(), false);
  }

  void open_container(json value) {
    if (open_.size() >= kMaxJsonDepth) {
      const std::size_t at = offset_of_level(text_, kMaxJsonDepth + 1);
      throw InputError(source_ + ": parse error at " + line_and_column(at + 1) +
                       ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    json* container = place(std::move(value));
    open_.push_back(Container{container, {}, 0});
  }

  // Stores `value` where the next value goes; the address stays valid while it is open,
  // because its parent gets no other member until it is closed.
  json* place(json value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Container& top = open_.back();
    if (top.value->is_array()) {
      ++top.next_index;
      top.value->push_back(std::move(value));
      return &top.value->back();
    }
    json& slot = (*top.value)[top.pending_key];
    slot = std::move(value);
    return &slot;
  }

  bool put(json value) {
    place(std::move(value));
    return true;
  }

  std::string line_and_column(std::size_t position) const {
    const std::size_t end = std::min(position, text_.size());
    std::size_t line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < end; ++i) {
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(end - line_start);
  }

  std::string_view text_;
  const std::string& source_;
  json root_;
  std::vector<Container> open_;
};

}  // namespace

json parse_json_document(std::string_view text, const std::string& source) {
  PathTrackingDomBuilder builder(text, source);
  json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true);
  return builder.take_result();
}

// ---- JsonNode -------------------------------------------------------------------------------

void JsonNode::fail(const std::string& message) const {
  throw InputError(source_ + ": " + describe_path(path_) + ": " + message);
}

void JsonNode::fail_type(const char* expected) const {
  fail(std::string("must be ") + expected + " (got " + value_->type_name() + ")");
}

JsonNode JsonNode::child(std::string child_path, const nlohmann::json& value) const {
  return JsonNode(value, std::move(child_path), source_);
}

void JsonNode::expect_object_with_keys(std::initializer_list<std::string_view> allowed) const {
  if (!value_->is_object()) fail_type("an object");
  for (const auto& item : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
    std::string known;
    for (std::string_view k : allowed) known += (known.empty() ? "" : ", ") + std::string(k);
    throw InputError(source_ + ": " + member_path(path_, item.key()) +
                     ": unknown key (known here: " + known + ")");
  }
}

bool JsonNode::has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::member(std::string_view key) const {
  if (!value_->is_object()) fail_type("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) {
    throw InputError(source_ + ": " + member_path(path_, key) + ": missing (required)");
  }
  return child(member_path(path_, key), *it);
}

std::optional<JsonNode> JsonNode::optional_member(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return member(key);
}

std::size_t JsonNode::array_size() const {
  if (!value_->is_array()) fail_type("an array");
  return value_->size();
}

JsonNode JsonNode::element(std::size_t index) const {
  if (index >= array_size()) fail("has no element " + std::to_string(index));
  return child(element_path(path_, index), (*value_)[index]);
}

double JsonNode::number() const {
  if (!value_->is_number()) fail_type("a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("must be a finite number (got " + format_number(v) + ")");
  return v;
}

long long JsonNode::integer() const {
  if (value_->is_number_unsigned()) {
    const auto v = value_->get<unsigned long long>();
    if (v > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
      fail("integer too large (got " + std::to_string(v) + ")");
    }
    return static_cast<long long>(v);
  }
  if (value_->is_number_integer()) return value_->get<long long>();
  if (value_->is_number()) {
    fail("must be an integer (got " + format_number(value_->get<double>()) + ")");
  }
  fail_type("an integer");
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail_type("true or false");
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail_type("a string");
  return value_->get<std::string>();
}

// ---- shared values ----------------------------------------------------------------------------

void read_numbers(const JsonNode& node, double* out, std::size_t count, const std::string& each) {
  const std::size_t n = node.array_size();
  if (n != count) {
    node.fail("must have " + std::to_string(count) + " numbers, " + each + " (got " +
              std::to_string(n) + ")");
  }
  for (std::size_t i = 0; i < count; ++i) out[i] = node.element(i).number();
}

double read_positive(const JsonNode& node) {
  const double v = node.number();
  if (!(v > 0.0)) node.fail("must be > 0 (got " + format_number(v) + ")");
  return v;
}

UnitQuaternion read_unit_quaternion(const JsonNode& node) {
  constexpr double kNormTolerance = 1e-6;
  node.expect_object_with_keys({"w", "x", "y", "z"});
  const UnitQuaternion q{node.member("w").number(), node.member("x").number(),
                         node.member("y").number(), node.member("z").number()};
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(std::abs(norm - 1.0) <= kNormTolerance)) {
    node.fail("must be a unit quaternion (got norm " + format_number(norm) + ")");
  }
  return q;
}

}  // namespace roam_host
