#include "bauvox/core/Expression.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "bauvox/core/MessageText.hpp"

namespace bauvox {

ExpressionError::ExpressionError(std::size_t position, const std::string& reason)
    : Error("at character " + std::to_string(position + 1) + ": " + reason), position_(position), reason_(reason) {}

std::size_t operandCount(ExpressionOp op) noexcept {
    switch (op) {
        case ExpressionOp::Number:
        case ExpressionOp::Layer:
        case ExpressionOp::Gradient:
        case ExpressionOp::Laplacian:
        case ExpressionOp::Previous:
        case ExpressionOp::Rate: return 0;
        case ExpressionOp::Negate:
        case ExpressionOp::Abs: return 1;
        case ExpressionOp::Add:
        case ExpressionOp::Subtract:
        case ExpressionOp::Multiply:
        case ExpressionOp::Divide:
        case ExpressionOp::Min:
        case ExpressionOp::Max: return 2;
        case ExpressionOp::Mask: return 3;
    }
    return 0;
}

std::string glslFloatLiteral(double v) {
    std::array<char, 40> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.9g", v);
    std::string text(buffer.data());
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
}

namespace {

bool isNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

/// Where the number starting at @p pos of @p text ends: digits and '.', then an optional exponent.
std::size_t numberEnd(std::string_view text, std::size_t pos) {
    std::size_t end = pos;
    while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.')) ++end;
    if (end < text.size() && (text[end] == 'e' || text[end] == 'E')) {
        std::size_t exponent = end + 1;
        if (exponent < text.size() && (text[exponent] == '+' || text[exponent] == '-')) ++exponent;
        if (exponent < text.size() && std::isdigit(static_cast<unsigned char>(text[exponent]))) {
            end = exponent;
            while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
        }
    }
    return end;
}

struct Function {
    std::string_view name;
    ExpressionOp op;
};
constexpr std::array<Function, 8> kFunctions{{
    {"abs", ExpressionOp::Abs},
    {"min", ExpressionOp::Min},
    {"max", ExpressionOp::Max},
    {"mask", ExpressionOp::Mask},
    {"grad", ExpressionOp::Gradient},
    {"laplacian", ExpressionOp::Laplacian},
    {"prev", ExpressionOp::Previous},
    {"rate", ExpressionOp::Rate},
}};

/// Recursive descent: sum := product (('+' | '-') product)*, product := unary (('*' | '/') unary)*,
/// unary := '-' unary | primary, primary := number | name | "quoted name" | function '(' args ')' | '(' sum ')'.
class Parser {
public:
    explicit Parser(std::string_view text) : text_(text) {}

    Expression parse() {
        skipSpace();
        if (pos_ == text_.size()) throw ExpressionError(0, "the expression is empty");
        sum(0);
        skipSpace();
        if (pos_ != text_.size()) fail("unexpected " + describeHere() + " after a complete expression");
        if (e_.layers.empty()) throw ExpressionError(0, "the expression reads no layer (a derived layer needs at least one)");
        return std::move(e_);
    }

private:
    [[noreturn]] void fail(const std::string& reason) const { throw ExpressionError(pos_, reason); }

    std::string describeHere() const {
        if (pos_ >= text_.size()) return "end of the expression";
        return quoteForMessage(std::string(text_.substr(pos_, 1)));
    }

    void skipSpace() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }

    bool accept(char c) {
        skipSpace();
        if (pos_ < text_.size() && text_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }

    void expect(char c, const char* what) {
        if (!accept(c)) fail(std::string("expected ") + what + ", found " + describeHere());
    }

    std::size_t add(ExpressionNode node) {
        e_.nodes.push_back(node);
        return e_.nodes.size() - 1;
    }

    std::size_t binary(ExpressionOp op, std::size_t a, std::size_t b, std::size_t at) {
        ExpressionNode n;
        n.op = op;
        n.operands[0] = a;
        n.operands[1] = b;
        n.position = at;
        return add(n);
    }

    void enter(std::size_t depth) const {
        if (depth > kMaxExpressionDepth) fail("nested more than " + std::to_string(kMaxExpressionDepth) + " deep");
    }

    std::size_t sum(std::size_t depth) {
        enter(depth);
        std::size_t left = product(depth + 1);
        for (;;) {
            skipSpace();
            const std::size_t at = pos_;
            if (accept('+')) {
                left = binary(ExpressionOp::Add, left, product(depth + 1), at);
            } else if (accept('-')) {
                left = binary(ExpressionOp::Subtract, left, product(depth + 1), at);
            } else {
                return left;
            }
        }
    }

    std::size_t product(std::size_t depth) {
        enter(depth);
        std::size_t left = unary(depth + 1);
        for (;;) {
            skipSpace();
            const std::size_t at = pos_;
            if (accept('*')) {
                left = binary(ExpressionOp::Multiply, left, unary(depth + 1), at);
            } else if (accept('/')) {
                left = binary(ExpressionOp::Divide, left, unary(depth + 1), at);
            } else {
                return left;
            }
        }
    }

    std::size_t unary(std::size_t depth) {
        enter(depth);
        skipSpace();
        const std::size_t at = pos_;
        if (accept('-')) {
            ExpressionNode n;
            n.op = ExpressionOp::Negate;
            n.operands[0] = unary(depth + 1);
            n.position = at;
            return add(n);
        }
        return primary(depth + 1);
    }

    /// A node of @p op (Layer, Gradient, Laplacian) reading layer @p name, written at @p at.
    std::size_t layer(std::string name, std::size_t at, ExpressionOp op = ExpressionOp::Layer) {
        if (name.empty()) throw ExpressionError(at, "a quoted layer name is empty");
        ExpressionNode n;
        n.op = op;
        n.position = at;
        const auto it = std::find(e_.layers.begin(), e_.layers.end(), name);
        n.layer = static_cast<std::size_t>(it - e_.layers.begin());
        if (it == e_.layers.end()) {
            e_.layers.push_back(std::move(name));
            e_.layerPositions.push_back(at);
        }
        return add(n);
    }

    std::size_t primary(std::size_t depth) {
        skipSpace();
        const std::size_t at = pos_;
        if (pos_ >= text_.size()) fail("expected a number, a layer name, a function or '(', found end of the expression");
        const char c = text_[pos_];
        if (c == '(') {
            ++pos_;
            const std::size_t inner = sum(depth + 1);
            expect(')', "')'");
            return inner;
        }
        if (c == '"') {
            const std::size_t close = text_.find('"', pos_ + 1);
            if (close == std::string_view::npos) fail("a quoted layer name has no closing '\"'");
            std::string name(text_.substr(pos_ + 1, close - pos_ - 1));
            pos_ = close + 1;
            return layer(std::move(name), at);
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
        if (isNameStart(c)) {
            std::size_t end = pos_;
            while (end < text_.size() && isNameChar(text_[end])) ++end;
            std::string name(text_.substr(pos_, end - pos_));
            pos_ = end;
            skipSpace();
            if (pos_ < text_.size() && text_[pos_] == '(') {
                const auto f = std::find_if(kFunctions.begin(), kFunctions.end(), [&](const Function& fn) { return fn.name == name; });
                if (f == kFunctions.end()) {
                    std::string known;
                    for (const Function& fn : kFunctions) known += (known.empty() ? "" : ", ") + std::string(fn.name);
                    throw ExpressionError(at, "unknown function " + quoteForMessage(name) + " (known: " + known + ")");
                }
                if (readsLayer(f->op)) return layerFunction(f->name, f->op);
                return call(f->name, f->op, at, depth);
            }
            return layer(std::move(name), at);
        }
        fail("expected a number, a layer name, a function or '(', found " + describeHere());
    }

    std::size_t call(std::string_view name, ExpressionOp op, std::size_t at, std::size_t depth) {
        expect('(', "'('");
        const std::size_t wanted = operandCount(op);
        ExpressionNode n;
        n.op = op;
        n.position = at;
        std::size_t count = 0;
        if (!accept(')')) {
            for (;;) {
                const std::size_t argument = sum(depth + 1);
                if (count < 3) n.operands[count] = argument;
                ++count;
                if (accept(')')) break;
                if (!accept(',')) fail("expected ',' or ')' in " + std::string(name) + "(...), found " + describeHere());
            }
        }
        if (count != wanted) {
            throw ExpressionError(at, std::string(name) + " takes " + std::to_string(wanted) + " argument" +
                                          (wanted == 1 ? "" : "s") + ", got " + std::to_string(count));
        }
        return add(n);
    }

    /// grad(name), laplacian(name), rate(name), prev(name) or prev(name, k): the argument is a layer
    /// name (plain or quoted), since the derivative is taken on that layer's own grid and the earlier
    /// step is one of its own; the node sits where the name does.
    std::size_t layerFunction(std::string_view function, ExpressionOp op) {
        expect('(', "'('");
        skipSpace();
        const std::size_t at = pos_;
        std::string name;
        if (pos_ < text_.size() && text_[pos_] == '"') {
            const std::size_t close = text_.find('"', pos_ + 1);
            if (close == std::string_view::npos) fail("a quoted layer name has no closing '\"'");
            name = std::string(text_.substr(pos_ + 1, close - pos_ - 1));
            pos_ = close + 1;
        } else if (pos_ < text_.size() && isNameStart(text_[pos_])) {
            std::size_t end = pos_;
            while (end < text_.size() && isNameChar(text_[end])) ++end;
            name = std::string(text_.substr(pos_, end - pos_));
            pos_ = end;
        } else {
            fail(std::string(function) + " takes the name of a layer read from a file, found " + describeHere());
        }
        double steps = 1.0;
        if (op == ExpressionOp::Previous && accept(',')) {
            skipSpace();
            const std::size_t countAt = pos_;
            const std::string wanted = "prev(a, k) takes a whole number of steps k in 1.." + std::to_string(kMaxStepsBack);
            if (pos_ >= text_.size() || !std::isdigit(static_cast<unsigned char>(text_[pos_]))) fail(wanted + ", found " + describeHere());
            const ExpressionNode count = e_.nodes[number()];
            e_.nodes.pop_back();
            if (!(count.number >= 1.0 && count.number <= static_cast<double>(kMaxStepsBack)) || count.number != std::floor(count.number)) {
                throw ExpressionError(countAt, wanted);
            }
            steps = count.number;
        }
        if (!accept(')')) {
            skipSpace();
            fail(std::string(function) + " takes the name of a layer read from a file, not an expression: expected " +
                 (op == ExpressionOp::Previous ? "',' or ')'" : "')'") + ", found " + describeHere());
        }
        const std::size_t node = layer(std::move(name), at, op);
        if (readsEarlierStep(op)) e_.nodes[node].number = steps;
        return node;
    }

    std::size_t number() {
        const std::size_t at = pos_;
        const std::size_t end = numberEnd(text_, pos_);
        const std::string_view token = text_.substr(at, end - at);
        double value = 0.0;
        const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (ec == std::errc::result_out_of_range) throw ExpressionError(at, "the number " + quoteForMessage(std::string(token)) + " is beyond a double");
        if (ec != std::errc() || ptr != token.data() + token.size()) {
            throw ExpressionError(at, "malformed number " + quoteForMessage(std::string(token)));
        }
        pos_ = end;
        if (pos_ < text_.size() && isNameStart(text_[pos_])) fail("a number runs into a name (write a space or an operator between them)");
        ExpressionNode n;
        n.op = ExpressionOp::Number;
        n.number = value;
        n.position = at;
        return add(n);
    }

    std::string_view text_;
    std::size_t pos_ = 0;
    Expression e_;
};

}  // namespace

std::size_t stepsBack(const ExpressionNode& node) noexcept {
    return readsEarlierStep(node.op) ? static_cast<std::size_t>(node.number) : 0;
}

std::string_view functionName(ExpressionOp op) noexcept {
    for (const Function& f : kFunctions) {
        if (f.op == op) return f.name;
    }
    return {};
}

Expression parseExpression(std::string_view text) {
    if (text.size() > kMaxExpressionLength) {
        throw ExpressionError(kMaxExpressionLength, "the expression is longer than " + std::to_string(kMaxExpressionLength) + " characters");
    }
    return Parser(text).parse();
}

std::string expressionLayerName(std::string_view name) {
    if (name.empty()) throw Error("a layer name in an expression cannot be empty");
    if (name.find('"') != std::string_view::npos) {
        throw Error("layer name " + quoteForMessage(std::string(name)) + " has a '\"' and cannot be written in an expression");
    }
    // A function's name is still a layer name when no '(' follows, so only the character rules count.
    const bool bare = isNameStart(name.front()) && std::all_of(name.begin(), name.end(), isNameChar);
    if (bare) return std::string(name);
    std::string quoted = "\"";
    quoted.append(name).append("\"");
    return quoted;
}

std::string renameLayerInExpression(std::string_view text, std::string_view from, std::string_view to) {
    const std::string written = expressionLayerName(to);
    std::string out;
    out.reserve(text.size());
    std::size_t pos = 0;
    while (pos < text.size()) {
        const char c = text[pos];
        if (c == '"') {
            // A quoted name, or an unclosed quote (kept as it is: it does not parse anyway).
            const std::size_t close = text.find('"', pos + 1);
            if (close == std::string_view::npos) {
                out.append(text.substr(pos));
                break;
            }
            const std::string_view name = text.substr(pos + 1, close - pos - 1);
            if (name == from) out += written;
            else out.append(text.substr(pos, close + 1 - pos));
            pos = close + 1;
        } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
            const std::size_t end = std::max(numberEnd(text, pos), pos + 1);
            out.append(text.substr(pos, end - pos));
            pos = end;
        } else if (isNameStart(c)) {
            std::size_t end = pos;
            while (end < text.size() && isNameChar(text[end])) ++end;
            const std::string_view name = text.substr(pos, end - pos);
            std::size_t next = end;
            while (next < text.size() && std::isspace(static_cast<unsigned char>(text[next]))) ++next;
            const bool calls = next < text.size() && text[next] == '(';  // a function, not a layer
            if (name == from && !calls) out += written;
            else out.append(name);
            pos = end;
        } else {
            out += c;
            ++pos;
        }
    }
    return out;
}

}  // namespace bauvox
