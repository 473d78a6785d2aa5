// json_input.hpp (internal) — reading hand-written JSON with errors that say where.
//
// `parse_json_document` builds the DOM through a SAX handler so that it can see what
// nlohmann's DOM parser hides: duplicate keys (the DOM silently keeps the last one) and the
// JSON path of a number too large for a double (the DOM reports only "number overflow").
// `JsonNode` walks the DOM carrying the path, so every check can name it:
// `scene.json: obstacles[1].semi_axes[0]: must be > 0 (got -1)`.
#ifndef ROAM_HOST_JSON_INPUT_HPP_INCLUDED
#define ROAM_HOST_JSON_INPUT_HPP_INCLUDED

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace roam_host {

/// Arrays and objects nest at most this deep; deeper is a parse error with line and column.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// The DOM of `text`; InputError `source: …` on malformed JSON or nesting deeper than
/// kMaxJsonDepth (with line and column), on a duplicate key or a number out of range (with the
/// JSON path).
nlohmann::json parse_json_document(std::string_view text, const std::string& source);

/// Shortest decimal text that reads back as `value` (for messages: "got 0.1", not 0.100…01).
std::string format_number(double value);

/// A value in a parsed document, with its JSON path and the name of the document's file.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string path, std::string source)
      : value_(&value), path_(std::move(path)), source_(std::move(source)) {}

  const std::string& path() const { return path_; }
  const nlohmann::json& json() const { return *value_; }

  /// Throws InputError `source: path: message`.
  [[noreturn]] void fail(const std::string& message) const;

  // Objects.
  /// Fails unless this is an object whose keys are all in `allowed` (naming the first other).
  void expect_object_with_keys(std::initializer_list<std::string_view> allowed) const;
  bool has(std::string_view key) const;
  /// The member `key`; fails naming the member's path when it is missing.
  JsonNode member(std::string_view key) const;
  std::optional<JsonNode> optional_member(std::string_view key) const;

  // Arrays.
  /// Fails unless this is an array.
  std::size_t array_size() const;
  JsonNode element(std::size_t index) const;

  // Scalars; each fails on a wrong type. Numbers must be finite.
  double number() const;
  long long integer() const;
  bool boolean() const;
  std::string string() const;

 private:
  JsonNode child(std::string child_path, const nlohmann::json& value) const;
  [[noreturn]] void fail_type(const char* expected) const;

  const nlohmann::json* value_;
  std::string path_;
  std::string source_;
};

// ---- values several file formats share (scenes, robots) -------------------------------------

/// Exactly `count` numbers into `out`; else fails "must have COUNT numbers, EACH (got N)"
/// (`each` says what they are, e.g. "one per dimension").
void read_numbers(const JsonNode& node, double* out, std::size_t count, const std::string& each);

/// A number > 0.
double read_positive(const JsonNode& node);

/// Unit quaternion {w, x, y, z} (Hamilton, w scalar).
struct UnitQuaternion {
  double w, x, y, z;
};
/// An object with exactly the keys w, x, y, z (all required) of norm 1 within 1e-6: users type
/// ~16 digits, anything further from unit length is a mistake, and normalizing it silently
/// would hide it.
UnitQuaternion read_unit_quaternion(const JsonNode& node);

}  // namespace roam_host

#endif  // ROAM_HOST_JSON_INPUT_HPP_INCLUDED
