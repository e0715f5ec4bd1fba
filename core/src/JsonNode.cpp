#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/MessageText.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bauvox/core/Error.hpp"

namespace bauvox {

using nlohmann::json;

namespace {

/// Messages of the JSON readers hold keys and strings from the file (a path like
/// `volumes[0].<key>`, `unknown mode "<name>"`): escaped here, once for every reader, so stderr
/// stays valid UTF-8 without control sequences. The limit leaves room for the lists of known names.
constexpr std::size_t kJsonMessageLimit = 1000;

}  // namespace

void JsonNode::fail(const std::string& reason) const {
    throw SceneError(escapeForMessage(path_, kJsonMessageLimit), escapeForMessage(reason, kJsonMessageLimit));
}

void JsonNode::expectObject() const {
    if (!value_->is_object()) fail("expected an object, got " + typeName());
}

void JsonNode::allowOnly(std::initializer_list<std::string_view> known) const {
    expectObject();
    for (const auto& [key, unused] : value_->items()) {
        if (std::find(known.begin(), known.end(), key) == known.end()) {
            std::string list;
            for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            JsonNode(unused, member(key)).fail("unknown key " + quoteForMessage(key) + " (known: " + list + ")");
        }
    }
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
    if (!value_->is_object()) return std::nullopt;
    const auto it = value_->find(key);
    if (it == value_->end()) return std::nullopt;
    return JsonNode(*it, member(key));
}

JsonNode JsonNode::at(std::string_view key) const {
    auto child = find(key);
    if (!child) JsonNode(*value_, member(key)).fail("missing");
    return *child;
}

std::vector<JsonNode> JsonNode::elements(std::size_t minCount) const {
    if (!value_->is_array()) fail("expected an array, got " + typeName());
    if (value_->size() < minCount) {
        fail("expected at least " + std::to_string(minCount) + " elements, got " + std::to_string(value_->size()));
    }
    std::vector<JsonNode> out;
    out.reserve(value_->size());
    for (std::size_t i = 0; i < value_->size(); ++i) {
        out.emplace_back((*value_)[i], path_ + "[" + std::to_string(i) + "]");
    }
    return out;
}

double JsonNode::number() const {
    if (!value_->is_number()) fail("expected a number, got " + typeName());
    const double v = value_->get<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
}

double JsonNode::number(double lo, double hi) const {
    const double v = number();
    if (v < lo || v > hi) fail("must be between " + format(lo) + " and " + format(hi) + ", got " + format(v));
    return v;
}

long long JsonNode::integer(long long lo, long long hi) const {
    if (!value_->is_number_integer()) fail("expected an integer, got " + typeName());
    if (value_->is_number_unsigned() && value_->get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
        fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi));
    }
    const long long v = value_->get<long long>();
    if (v < lo || v > hi) {
        fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + std::to_string(v));
    }
    return v;
}

std::string JsonNode::string() const {
    if (!value_->is_string()) fail("expected a string, got " + typeName());
    return value_->get<std::string>();
}

bool JsonNode::boolean() const {
    if (!value_->is_boolean()) fail("expected true or false, got " + typeName());
    return value_->get<bool>();
}

std::vector<double> JsonNode::numbers(std::size_t count) const {
    if (!value_->is_array() || value_->size() != count) {
        fail("expected an array of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (const JsonNode& e : elements()) out.push_back(e.number());
    return out;
}

glm::dvec3 JsonNode::vec3() const {
    const auto v = numbers(3);
    return {v[0], v[1], v[2]};
}

std::string JsonNode::format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string JsonNode::member(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string JsonNode::typeName() const {
    if (value_->is_number()) return "a number";
    if (value_->is_string()) return "a string";
    if (value_->is_boolean()) return "a boolean";
    if (value_->is_null()) return "null";
    if (value_->is_array()) return "an array";
    return "an object";
}

namespace {

std::size_t lineOf(std::string_view text, std::size_t byte, std::size_t& column) {
    std::size_t line = 1;
    column = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return line;
}

}  // namespace

json parseJsonDocument(std::string_view text) {
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        std::size_t column = 0;
        const std::size_t line = lineOf(text, e.byte == 0 ? 0 : e.byte - 1, column);
        std::string reason = e.what();
        if (const auto p = reason.find("parse error"); p != std::string::npos) reason = reason.substr(p);
        // nlohmann's message quotes the bytes it last read ("last read: '...'"), raw.
        throw SceneError("", "invalid JSON at line " + std::to_string(line) + ", column " +
                                 std::to_string(column) + ": " + escapeForMessage(reason, kJsonMessageLimit));
    } catch (const json::exception& e) {
        // Not a syntax error but still the document's fault, e.g. out_of_range 406 for a number
        // beyond a double ("1e400"; found by fuzz_scene_json). It has no position.
        throw SceneError("", "invalid JSON: " + escapeForMessage(e.what(), kJsonMessageLimit));
    }
}

}  // namespace bauvox
