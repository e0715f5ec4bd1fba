#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

namespace bauvox {

/// A value of a parsed JSON document together with its path in the document ("lines[2].start"),
/// so that every error can say where it is. The strict readers of bauvox's JSON files (scenes,
/// GPR surveys, control points) are written with it: each accessor checks the type and range and
/// throws SceneError(path, reason) otherwise.
///
/// Holds a reference: the document must outlive the node.
class JsonNode {
public:
    JsonNode(const nlohmann::json& value, std::string path) : value_(&value), path_(std::move(path)) {}

    const nlohmann::json& value() const noexcept { return *value_; }
    /// The JSON path of this value; empty for the document root.
    const std::string& path() const noexcept { return path_; }

    /// @throws SceneError(path(), reason), always.
    [[noreturn]] void fail(const std::string& reason) const;

    /// @throws SceneError unless this is an object.
    void expectObject() const;
    /// Every key must be one of @p known; a typo is reported with the list of valid keys.
    void allowOnly(std::initializer_list<std::string_view> known) const;
    /// The member @p key, or nullopt.
    std::optional<JsonNode> find(std::string_view key) const;
    /// The member @p key. @throws SceneError "missing" if absent.
    JsonNode at(std::string_view key) const;
    /// The elements of an array with at least @p minCount of them.
    std::vector<JsonNode> elements(std::size_t minCount = 0) const;

    /// A finite number.
    double number() const;
    /// A finite number in [lo, hi].
    double number(double lo, double hi) const;
    /// An integer in [lo, hi].
    long long integer(long long lo, long long hi) const;
    std::string string() const;
    bool boolean() const;
    /// An array of exactly @p count finite numbers.
    std::vector<double> numbers(std::size_t count) const;
    glm::dvec3 vec3() const;

    /// Shortest round-trip text of @p v, for messages.
    static std::string format(double v);

private:
    std::string member(std::string_view key) const;
    std::string typeName() const;

    const nlohmann::json* value_;
    std::string path_;
};

/// Parses a JSON document. @throws SceneError("", "invalid JSON at line L, column C: ...").
nlohmann::json parseJsonDocument(std::string_view text);

}  // namespace bauvox
