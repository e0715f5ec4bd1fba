#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Error.hpp"

namespace bauvox {

/// What one node of a derived layer's expression does.
enum class ExpressionOp : std::uint8_t {
    Number,    ///< a constant
    Layer,     ///< the value of another layer at the sample's building point
    Negate,    ///< -a
    Add,       ///< a + b
    Subtract,  ///< a - b
    Multiply,  ///< a * b
    Divide,    ///< a / b
    Abs,       ///< abs(a)
    Min,       ///< min(a, b); NaN if either is NaN
    Max,       ///< max(a, b); NaN if either is NaN
    Mask,      ///< mask(a, lo, hi): a where lo <= a <= hi, else NaN (transparent)
    Gradient,  ///< grad(a): |gradient| of file layer a in building space, a's units per metre (Derivatives.hpp)
    Laplacian, ///< laplacian(a): the Laplacian of file layer a in building space, a's units per m^2
    Previous,  ///< prev(a, k): file layer a as it was k of its steps earlier (number: k); NaN if it has none
    Rate,      ///< rate(a): (a - prev(a, 1)) / the time between them, a's units per second (per step without times)
};

/// Most steps back prev(a, k) reaches.
inline constexpr std::size_t kMaxStepsBack = 1000000;

/// True for the nodes that read a layer: its value (Layer), a derivative of it (Gradient,
/// Laplacian) or an earlier step of it (Previous, Rate).
constexpr bool readsLayer(ExpressionOp op) noexcept {
    return op == ExpressionOp::Layer || op == ExpressionOp::Gradient || op == ExpressionOp::Laplacian ||
           op == ExpressionOp::Previous || op == ExpressionOp::Rate;
}

/// True for the nodes that read an earlier time step of their layer (Previous, Rate).
constexpr bool readsEarlierStep(ExpressionOp op) noexcept { return op == ExpressionOp::Previous || op == ExpressionOp::Rate; }

/// One node of an Expression. Operands index Expression::nodes (always earlier nodes).
struct ExpressionNode {
    ExpressionOp op = ExpressionOp::Number;
    double number = 0.0;
    /// The nodes that read a layer (readsLayer): index into Expression::layers.
    std::size_t layer = 0;
    std::size_t operands[3] = {0, 0, 0};
    /// Character offset of the node in the text (0-based), for messages.
    std::size_t position = 0;
    bool operator==(const ExpressionNode&) const = default;
};

/// How many steps back a Previous or Rate node reads (0 for the other nodes).
std::size_t stepsBack(const ExpressionNode& node) noexcept;

/// A parsed derived-layer expression (docs/scene-format.md, "Derived layers"): a small tree stored
/// as a flat list, operands before the nodes that use them, the root last. No VTK, GL or Qt types:
/// the renderers compile it (GLSL) or evaluate it (CPU) from this one description.
struct Expression {
    std::vector<ExpressionNode> nodes;
    /// The distinct layer names it reads, in the order they first appear (the first is the one
    /// whose grid a derived layer takes by default).
    std::vector<std::string> layers;
    /// Where each of `layers` first appears in the text.
    std::vector<std::size_t> layerPositions;

    std::size_t root() const noexcept { return nodes.size() - 1; }
    bool operator==(const Expression&) const = default;
};

/// An expression that does not parse: what is wrong and where (0-based character offset).
class ExpressionError : public Error {
public:
    ExpressionError(std::size_t position, const std::string& reason);
    std::size_t position() const noexcept { return position_; }
    /// The reason without the position.
    const std::string& reason() const noexcept { return reason_; }

private:
    std::size_t position_;
    std::string reason_;
};

/// Longest expression text accepted (characters); deeper nesting than kMaxExpressionDepth is refused.
inline constexpr std::size_t kMaxExpressionLength = 4096;
inline constexpr std::size_t kMaxExpressionDepth = 64;

/// Parses @p text: numbers, layer names (letters, digits, '_', '.', not starting with a digit; a
/// name with other characters is written in double quotes), + - * / with the usual precedence,
/// unary -, parentheses, abs(a), min(a, b), max(a, b), mask(a, lo, hi), grad(name), laplacian(name),
/// prev(name), prev(name, k), rate(name).
/// @throws ExpressionError for empty or garbled text, unknown functions, wrong argument counts,
///         grad, laplacian, prev or rate of anything but a layer name, a step count k that is not
///         an integer in 1..kMaxStepsBack, numbers beyond a double, an expression that reads no
///         layer. (Whether their layer is a file layer is the scene's check.)
Expression parseExpression(std::string_view text);

/// Layer @p name as an expression writes it: bare when parseExpression reads it as a name
/// (letters, digits, '_', '.', not starting with a digit, not a function name followed by '('),
/// else in double quotes. @throws Error for a name that cannot be written (empty, or with a '"').
std::string expressionLayerName(std::string_view name);

/// @p text with every reference to layer @p from (bare or quoted, also inside grad(...) and the
/// other functions) written as layer @p to, the rest unchanged character for character: what a
/// rename does to the expressions that read the layer. Text that does not parse is still renamed
/// where its names can be told apart.
/// @throws Error if @p to cannot be written (expressionLayerName).
std::string renameLayerInExpression(std::string_view text, std::string_view from, std::string_view to);

/// The GLSL/C++ semantics of one operation on already evaluated operands (NaN propagates; see
/// ExpressionOp). The one place both the CPU evaluation and the tests take them from.
template <class T> T applyExpressionOp(ExpressionOp op, T a, T b, T c) noexcept {
    const T nan = std::numeric_limits<T>::quiet_NaN();
    switch (op) {
        case ExpressionOp::Number:
        case ExpressionOp::Layer:
        case ExpressionOp::Gradient:
        case ExpressionOp::Laplacian:
        case ExpressionOp::Previous:
        case ExpressionOp::Rate: return a;
        case ExpressionOp::Negate: return -a;
        case ExpressionOp::Add: return a + b;
        case ExpressionOp::Subtract: return a - b;
        case ExpressionOp::Multiply: return a * b;
        case ExpressionOp::Divide: return a / b;
        case ExpressionOp::Abs: return std::abs(a);
        case ExpressionOp::Min: return (std::isnan(a) || std::isnan(b)) ? nan : (b < a ? b : a);
        case ExpressionOp::Max: return (std::isnan(a) || std::isnan(b)) ? nan : (b > a ? b : a);
        case ExpressionOp::Mask: return (a >= b && a <= c) ? a : nan;
    }
    return nan;
}

/// The name @p op is written with in an expression ("abs", "grad", ...); empty for the operations
/// written with symbols, numbers and layer names.
std::string_view functionName(ExpressionOp op) noexcept;

/// How many operands @p op takes (0 for numbers and the nodes that read a layer).
std::size_t operandCount(ExpressionOp op) noexcept;

/// Evaluates @p e with `layerValue(node)` what a node reading a layer (readsLayer) gives at the
/// sample: the value of e.layers[node.layer] (op Layer), its gradient magnitude, Laplacian, value
/// node.number steps earlier, rate of change. T: float in the reference renderer, double on the
/// grid. @p scratch is reused between calls (nodes.size()).
template <class T, class LayerValue>
T evaluateExpression(const Expression& e, LayerValue&& layerValue, std::vector<T>& scratch) {
    scratch.resize(e.nodes.size());
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        const ExpressionNode& n = e.nodes[i];
        switch (n.op) {
            case ExpressionOp::Number: scratch[i] = static_cast<T>(n.number); break;
            case ExpressionOp::Layer:
            case ExpressionOp::Gradient:
            case ExpressionOp::Laplacian:
            case ExpressionOp::Previous:
            case ExpressionOp::Rate: scratch[i] = layerValue(n); break;
            case ExpressionOp::Negate:
            case ExpressionOp::Add:
            case ExpressionOp::Subtract:
            case ExpressionOp::Multiply:
            case ExpressionOp::Divide:
            case ExpressionOp::Abs:
            case ExpressionOp::Min:
            case ExpressionOp::Max:
            case ExpressionOp::Mask:
                scratch[i] = applyExpressionOp<T>(n.op, scratch[n.operands[0]], scratch[n.operands[1]], scratch[n.operands[2]]);
                break;
        }
    }
    return scratch[e.root()];
}

/// A float literal GLSL reads back as the same float (9 significant digits, always with a point
/// or exponent).
std::string glslFloatLiteral(double v);

/// The expression as GLSL: `layerCode(node)` gives the GLSL expression (a float) of what a node
/// reading a layer gives (as for evaluateExpression);
/// the helpers (exprAdd, ..., exprMask) come from shaders/raycast/layers.glsl. The arithmetic goes
/// through helpers that test for NaN because GLSL compilers fold 0 * x to 0 (Mesa does, `precise`
/// or not), which would show what a NaN operand (outside its box, masked) must hide.
template <class LayerCode> std::string expressionToGlsl(const Expression& e, LayerCode&& layerCode) {
    std::vector<std::string> code(e.nodes.size());
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        const ExpressionNode& n = e.nodes[i];
        const auto arg = [&](int k) -> const std::string& { return code[n.operands[k]]; };
        switch (n.op) {
            case ExpressionOp::Number: code[i] = glslFloatLiteral(n.number); break;
            case ExpressionOp::Layer:
            case ExpressionOp::Gradient:
            case ExpressionOp::Laplacian:
            case ExpressionOp::Previous:
            case ExpressionOp::Rate: code[i] = layerCode(n); break;
            case ExpressionOp::Negate: code[i] = "(-" + arg(0) + ")"; break;
            case ExpressionOp::Add: code[i] = "exprAdd(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Subtract: code[i] = "exprSub(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Multiply: code[i] = "exprMul(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Divide: code[i] = "exprDiv(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Abs: code[i] = "abs(" + arg(0) + ")"; break;
            case ExpressionOp::Min: code[i] = "exprMin(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Max: code[i] = "exprMax(" + arg(0) + ", " + arg(1) + ")"; break;
            case ExpressionOp::Mask: code[i] = "exprMask(" + arg(0) + ", " + arg(1) + ", " + arg(2) + ")"; break;
        }
    }
    return code[e.root()];
}

}  // namespace bauvox
