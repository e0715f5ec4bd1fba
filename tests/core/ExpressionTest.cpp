// Derived layers' expressions: the parser (precedence, functions, positions in errors), the
// semantics both renderers share, the scene checks (unknown layer, cycles, JSON path) and the
// grid a derived layer takes.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Expression.hpp"
#include "bauvox/core/SceneJson.hpp"

using namespace bauvox;

namespace {

/// Evaluates @p text with the named layers' values from @p values.
double eval(const std::string& text, const std::map<std::string, double>& values) {
    const Expression e = parseExpression(text);
    std::vector<double> scratch;
    return evaluateExpression<double>(e, [&](const ExpressionNode& n) { return values.at(e.layers[n.layer]); }, scratch);
}

/// The error position (0-based) and reason of an expression that must not parse.
std::pair<std::size_t, std::string> parseError(const std::string& text) {
    try {
        parseExpression(text);
    } catch (const ExpressionError& e) {
        return {e.position(), e.reason()};
    }
    ADD_FAILURE() << "parsed: " << text;
    return {0, ""};
}

std::string sceneError(const std::string& layers) {
    try {
        parseScene(R"({"bauvox_scene": 1, "volumes": [)" + layers + "]}", "/base");
    } catch (const SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "scene accepted: " << layers;
    return "";
}

const std::string kFileLayers = R"({"name": "t", "file": "t.vdb"}, {"name": "t_ref", "file": "ref.vdb"})";

}  // namespace

TEST(Expression, PrecedenceAndAssociativity) {
    const std::map<std::string, double> v{{"a", 2.0}, {"b", 3.0}, {"c", 5.0}};
    EXPECT_DOUBLE_EQ(eval("a + b * c", v), 17.0);
    EXPECT_DOUBLE_EQ(eval("(a + b) * c", v), 25.0);
    EXPECT_DOUBLE_EQ(eval("a - b - c", v), -6.0);       // left to right
    EXPECT_DOUBLE_EQ(eval("c / a / 5", v), 0.5);
    EXPECT_DOUBLE_EQ(eval("-a * b", v), -6.0);
    EXPECT_DOUBLE_EQ(eval("a - -b", v), 5.0);
    EXPECT_DOUBLE_EQ(eval("--a", v), 2.0);
    EXPECT_DOUBLE_EQ(eval("a * 1.5e1 + .5", v), 30.5);
    EXPECT_DOUBLE_EQ(eval("abs(a - c) * 2", v), 6.0);
    EXPECT_DOUBLE_EQ(eval("min(a, b) + max(b, c)", v), 7.0);
    EXPECT_DOUBLE_EQ(eval("max(min(a, b), min(c, 4))", v), 4.0);
}

TEST(Expression, LayersInOrderOfFirstUseWithPositions) {
    const Expression e = parseExpression("abs(temperature - temperature_ref) * 2 + temperature");
    ASSERT_EQ(e.layers.size(), 2u);
    EXPECT_EQ(e.layers[0], "temperature");
    EXPECT_EQ(e.layers[1], "temperature_ref");
    EXPECT_EQ(e.layerPositions[0], 4u);
    EXPECT_EQ(e.layerPositions[1], 18u);
    const Expression quoted = parseExpression(R"("air velocity" * 2)");
    ASSERT_EQ(quoted.layers.size(), 1u);
    EXPECT_EQ(quoted.layers[0], "air velocity");
    // A layer may be called like a function name as long as it is not called.
    EXPECT_EQ(parseExpression("abs + 1").layers[0], "abs");
}

TEST(Expression, MaskAndNanSemantics) {
    const double nan = std::nan("");
    EXPECT_DOUBLE_EQ(eval("mask(a, 1, 3)", {{"a", 2.0}}), 2.0);
    EXPECT_DOUBLE_EQ(eval("mask(a, 1, 3)", {{"a", 1.0}}), 1.0);  // bounds included
    EXPECT_DOUBLE_EQ(eval("mask(a, 1, 3)", {{"a", 3.0}}), 3.0);
    EXPECT_TRUE(std::isnan(eval("mask(a, 1, 3)", {{"a", 3.5}})));
    EXPECT_TRUE(std::isnan(eval("mask(a, 1, 3)", {{"a", nan}})));
    // NaN (outside an operand's box, no data) propagates through everything, min and max included.
    EXPECT_TRUE(std::isnan(eval("min(a, 1)", {{"a", nan}})));
    EXPECT_TRUE(std::isnan(eval("max(1, a)", {{"a", nan}})));
    EXPECT_TRUE(std::isnan(eval("abs(a) * 0 + 1", {{"a", nan}})));
    EXPECT_TRUE(std::isnan(eval("mask(b, a, 3)", {{"a", nan}, {"b", 2.0}})));
}

TEST(Expression, ErrorsSayWhereAndWhat) {
    EXPECT_EQ(parseError("").second, "the expression is empty");
    EXPECT_EQ(parseError("   ").second, "the expression is empty");
    auto [at, why] = parseError("abs(t - ) * 2");
    EXPECT_EQ(at, 8u);
    EXPECT_NE(why.find("expected a number, a layer name"), std::string::npos) << why;
    std::tie(at, why) = parseError("(a + b");
    EXPECT_EQ(at, 6u);
    EXPECT_NE(why.find("expected ')'"), std::string::npos) << why;
    std::tie(at, why) = parseError("a + b)");
    EXPECT_EQ(at, 5u);
    EXPECT_NE(why.find("after a complete expression"), std::string::npos) << why;
    std::tie(at, why) = parseError("2 * sqrt(a)");
    EXPECT_EQ(at, 4u);
    EXPECT_NE(why.find("unknown function \"sqrt\""), std::string::npos) << why;
    std::tie(at, why) = parseError("min(a)");
    EXPECT_EQ(at, 0u);
    EXPECT_EQ(why, "min takes 2 arguments, got 1");
    EXPECT_EQ(parseError("mask(a, 1)").second, "mask takes 3 arguments, got 2");
    EXPECT_EQ(parseError("abs(a, b)").second, "abs takes 1 argument, got 2");
    EXPECT_EQ(parseError("1 + 2").second, "the expression reads no layer (a derived layer needs at least one)");
    std::tie(at, why) = parseError("a * 1e999");
    EXPECT_EQ(at, 4u);
    EXPECT_NE(why.find("beyond a double"), std::string::npos) << why;
    EXPECT_NE(parseError("a * 1.2.3").second.find("malformed number"), std::string::npos);
    EXPECT_NE(parseError("2a").second.find("runs into a name"), std::string::npos);
    EXPECT_NE(parseError("a + \"b").second.find("no closing"), std::string::npos);
    EXPECT_NE(parseError("a + \x01").second.find("\\x01"), std::string::npos) << "control bytes are escaped";
    EXPECT_NE(parseError(std::string(200, '(') + "a" + std::string(200, ')')).second.find("nested more than"), std::string::npos);
    EXPECT_NE(parseError(std::string(kMaxExpressionLength + 1, 'a')).second.find("longer than"), std::string::npos);
}

TEST(Expression, GlslKeepsTheTreeAndTheNumbers) {
    const Expression e = parseExpression("abs(a - b) * 0.1 + mask(a, -1, 2) / max(b, 3)");
    const std::string glsl = expressionToGlsl(e, [](const ExpressionNode& n) { return std::string("o").append(std::to_string(n.layer)); });
    EXPECT_EQ(glsl, "exprAdd(exprMul(abs(exprSub(o0, o1)), 0.1), exprDiv(exprMask(o0, (-1.0), 2.0), exprMax(o1, 3.0)))");
}

TEST(DerivedLayerScene, ParsesAndWritesTheExpression) {
    const Scene s = parseScene(R"({"bauvox_scene": 1, "volumes": [)" + kFileLayers +
                                   R"(, {"name": "difference", "expression": "abs(t - t_ref) * 2", "grid_layer": "t_ref", "mode": "cross-section"}]})",
                               "/base");
    ASSERT_EQ(s.volumes.size(), 3u);
    EXPECT_TRUE(s.volumes[2].derived());
    EXPECT_FALSE(s.volumes[0].derived());
    EXPECT_EQ(s.volumes[2].expression, "abs(t - t_ref) * 2");
    EXPECT_EQ(s.volumes[2].gridLayer, "t_ref");
    EXPECT_TRUE(s.volumes[2].file.empty());
    const std::string text = sceneToJson(s, "/base");
    EXPECT_NE(text.find("\"expression\": \"abs(t - t_ref) * 2\""), std::string::npos) << text;
    EXPECT_EQ(parseScene(text, "/base"), s);
    EXPECT_EQ(derivedGridSource(s, 2), 1u);
}

TEST(DerivedLayerScene, ErrorsNameTheJsonPathAndThePosition) {
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "abs(t - tref)"})J"),
              "volumes[2].expression: at character 9: unknown layer \"tref\" (in \"abs(t - tref)\")");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": "t - * 2"})"),
              "volumes[2].expression: at character 5: expected a number, a layer name, a function or '(', found \"*\" (in \"t - * 2\")");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": ""})"), "volumes[2].expression: at character 1: the expression is empty");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": "d + t"})"),
              "volumes[2].expression: at character 1: a derived layer cannot read itself (in \"d + t\")");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "file": "d.vdb", "expression": "t"})"),
              "volumes[2]: give either \"file\" or \"expression\", not both");
    EXPECT_EQ(sceneError(R"({"name": "d"})"), "volumes[0]: needs a \"file\" or an \"expression\"");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": "t", "time": {"offset": 1}})"),
              "volumes[2].time: a derived layer (\"expression\") has no time of its own: its operands have theirs");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": "t", "grid_layer": "x"})"), "volumes[2].grid_layer: unknown layer \"x\"");
    EXPECT_EQ(sceneError(kFileLayers + R"(, {"name": "d", "expression": "t"}, {"name": "e", "expression": "t", "grid_layer": "d"})"),
              "volumes[3].grid_layer: must name a layer read from a file, not derived layer \"d\"");
    EXPECT_EQ(sceneError(R"({"name": "t", "file": "t.vdb", "grid_layer": "t"})"),
              "volumes[0].grid_layer: only a derived layer (\"expression\") takes its grid from another layer");
}

TEST(DerivedLayerScene, CyclesAreRefusedWithTheChain) {
    // a -> b -> c -> a; the error is reported at the layer where the search closes the cycle.
    const std::string e = sceneError(kFileLayers + R"(, {"name": "a", "expression": "b + t"}, {"name": "b", "expression": "2 * c"},
                                                       {"name": "c", "expression": "t_ref - a"})");
    EXPECT_EQ(e, "volumes[4].expression: at character 9: derived layers read each other in a cycle: \"a\" -> \"b\" -> \"c\" -> \"a\" (in \"t_ref - a\")");
    // A chain that does not close is fine, and a derived layer's grid follows its first operand to a file layer.
    const Scene s = parseScene(R"({"bauvox_scene": 1, "volumes": [)" + kFileLayers +
                                   R"(, {"name": "a", "expression": "b + t"}, {"name": "b", "expression": "t_ref * 2"}]})",
                               "/base");
    EXPECT_EQ(derivedGridSource(s, 2), 1u) << "a's first operand b takes t_ref's grid";
    EXPECT_EQ(derivedGridSource(s, 3), 1u);
    EXPECT_EQ(derivedGridSource(s, 0), 0u);
}

TEST(Expression, GradAndLaplacianTakeALayerName) {
    const Expression e = parseExpression("grad(t) * 2 + laplacian(\"air temperature\") - t");
    ASSERT_EQ(e.layers.size(), 2u);
    EXPECT_EQ(e.layers[0], "t");
    EXPECT_EQ(e.layers[1], "air temperature");
    EXPECT_EQ(e.layerPositions[0], 5u) << "the node sits where its layer's name does";
    EXPECT_EQ(e.nodes[0].op, ExpressionOp::Gradient);
    EXPECT_EQ(e.nodes[3].op, ExpressionOp::Laplacian);
    EXPECT_EQ(e.nodes[3].layer, 1u);
    // The leaf callback says which of a layer's quantities a node reads.
    std::vector<double> scratch;
    const double v = evaluateExpression<double>(
        e,
        [](const ExpressionNode& n) {
            if (n.op == ExpressionOp::Gradient) return 10.0 + static_cast<double>(n.layer);
            if (n.op == ExpressionOp::Laplacian) return 100.0 + static_cast<double>(n.layer);
            return 1000.0 + static_cast<double>(n.layer);
        },
        scratch);
    EXPECT_DOUBLE_EQ(v, 10.0 * 2 + 101.0 - 1000.0);
    const std::string glsl = expressionToGlsl(e, [](const ExpressionNode& n) {
        return std::string(functionName(n.op).empty() ? "v" : functionName(n.op)).append(std::to_string(n.layer));
    });
    EXPECT_EQ(glsl, "exprSub(exprAdd(exprMul(grad0, 2.0), laplacian1), v0)");
}

TEST(Expression, GradOfAnythingButANameIsAnErrorAtItsArgument) {
    auto [at, why] = parseError("grad(t - 1)");
    EXPECT_EQ(at, 7u);
    EXPECT_EQ(why, "grad takes the name of a layer read from a file, not an expression: expected ')', found \"-\"");
    std::tie(at, why) = parseError("2 * laplacian( 3)");
    EXPECT_EQ(at, 15u);
    EXPECT_EQ(why, "laplacian takes the name of a layer read from a file, found \"3\"");
    std::tie(at, why) = parseError("grad(abs(t))");
    EXPECT_EQ(at, 8u) << why;
    std::tie(at, why) = parseError("grad()");
    EXPECT_EQ(at, 5u);
    EXPECT_EQ(why, "grad takes the name of a layer read from a file, found \")\"");
    EXPECT_EQ(parseError("grad(t, u)").first, 6u);
    EXPECT_EQ(parseExpression("grad + 1").layers[0], "grad") << "grad names a function only when called";
    EXPECT_NE(parseError("sqrt(t)").second.find("known: abs, min, max, mask, grad, laplacian, prev, rate"), std::string::npos);
}

TEST(DerivedLayerScene, DerivativesOfDerivedLayersAreRefusedWithThePosition) {
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "t - t_ref"}, {"name": "g", "expression": "t + grad(d)"})J"),
              "volumes[3].expression: at character 10: grad takes a layer read from a file, not derived layer \"d\" (in \"t + grad(d)\")");
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "laplacian(dx)"})J"),
              "volumes[2].expression: at character 11: unknown layer \"dx\" (in \"laplacian(dx)\")");
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "grad(d)"})J"),
              "volumes[2].expression: at character 6: a derived layer cannot read itself (in \"grad(d)\")");
    const Scene s = parseScene(R"({"bauvox_scene": 1, "volumes": [)" + kFileLayers +
                                   R"J(, {"name": "g", "expression": "grad(t_ref) + laplacian(t)"}]})J",
                               "/base");
    EXPECT_EQ(derivedGridSource(s, 2), 1u) << "the grid of the first layer read, under grad too";
}

TEST(Expression, PrevAndRateReadEarlierSteps) {
    const Expression e = parseExpression("prev(t) + prev(t, 3) * rate(\"t 2\")");
    ASSERT_EQ(e.layers.size(), 2u);
    EXPECT_EQ(e.nodes[0].op, ExpressionOp::Previous);
    EXPECT_EQ(stepsBack(e.nodes[0]), 1u);
    EXPECT_EQ(e.nodes[1].op, ExpressionOp::Previous);
    EXPECT_EQ(stepsBack(e.nodes[1]), 3u);
    EXPECT_EQ(e.nodes[2].op, ExpressionOp::Rate);
    EXPECT_EQ(stepsBack(e.nodes[2]), 1u) << "rate looks one step back";
    EXPECT_EQ(e.nodes[2].layer, 1u);
    EXPECT_EQ(e.layerPositions[1], 28u) << "the opening quote";
    EXPECT_EQ(stepsBack(parseExpression("grad(t)").nodes[0]), 0u);
    EXPECT_EQ(parseError("prev(t, 0)"), std::make_pair(std::size_t{8}, std::string("prev(a, k) takes a whole number of steps k in 1..1000000")));
    EXPECT_EQ(parseError("prev(t, 1.5)").first, 8u);
    EXPECT_EQ(parseError("prev(t, 2000000)").first, 8u);
    EXPECT_EQ(parseError("prev(t, k)"), std::make_pair(std::size_t{8}, std::string("prev(a, k) takes a whole number of steps k in 1..1000000, found \"k\"")));
    EXPECT_EQ(parseError("prev(t, 2"), std::make_pair(std::size_t{9}, std::string("prev takes the name of a layer read from a file, not an expression: expected ',' or ')', found end of the expression")));
    EXPECT_EQ(parseError("rate(t, 1)").second, "rate takes the name of a layer read from a file, not an expression: expected ')', found \",\"");
    EXPECT_EQ(parseError("rate(2 * t)").first, 5u);
}

TEST(DerivedLayerScene, TimeOperatorsOfDerivedLayersAreRefused) {
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "t - t_ref"}, {"name": "g", "expression": "rate(d)"})J"),
              "volumes[3].expression: at character 6: rate takes a layer read from a file, not derived layer \"d\" (in \"rate(d)\")");
    EXPECT_EQ(sceneError(kFileLayers + R"J(, {"name": "d", "expression": "t - t_ref"}, {"name": "g", "expression": "t - prev(d, 2)"})J"),
              "volumes[3].expression: at character 10: prev takes a layer read from a file, not derived layer \"d\" (in \"t - prev(d, 2)\")");
}

TEST(Expression, LayerNamesAreWrittenBareOrQuoted) {
    EXPECT_EQ(expressionLayerName("t_ref"), "t_ref");
    EXPECT_EQ(expressionLayerName("abs"), "abs") << "a function's name without '(' is a layer";
    EXPECT_EQ(expressionLayerName("air velocity"), "\"air velocity\"");
    EXPECT_EQ(expressionLayerName("2nd"), "\"2nd\"");
    EXPECT_THROW(expressionLayerName(""), Error);
    EXPECT_THROW(expressionLayerName("say \"hi\""), Error);
    // What it writes reads back as the one layer.
    for (const std::string name : {"t_ref", "air velocity", "2nd", "a-b", "x.y"}) {
        const Expression e = parseExpression(expressionLayerName(name) + " * 2");
        ASSERT_EQ(e.layers.size(), 1u) << name;
        EXPECT_EQ(e.layers[0], name);
    }
}

TEST(Expression, RenamingALayerRewritesEveryReferenceAndNothingElse) {
    EXPECT_EQ(renameLayerInExpression("abs(t - t_ref) * 2 + grad(t) + prev( t , 2)", "t", "temperature"),
              "abs(temperature - t_ref) * 2 + grad(temperature) + prev( temperature , 2)");
    // Quoted references, a new name that needs quotes, numbers with exponents, functions of the old name.
    EXPECT_EQ(renameLayerInExpression("\"t\" + 1e5 * t2 - max(t, 2.5e-3)", "t", "air temp"), "\"air temp\" + 1e5 * t2 - max(\"air temp\", 2.5e-3)");
    EXPECT_EQ(renameLayerInExpression("abs(abs)", "abs", "speed"), "abs(speed)") << "the function stays, the layer named abs is renamed";
    EXPECT_EQ(renameLayerInExpression("e + 2e3", "e", "energy"), "energy + 2e3") << "an exponent is not a layer";
    EXPECT_EQ(renameLayerInExpression("t - \"unclosed", "t", "u"), "u - \"unclosed");
    // The renamed text parses to the same tree with the new name.
    const std::string before = "mask(a, 0, 1) / (rate(a) + b)";
    Expression renamed = parseExpression(renameLayerInExpression(before, "a", "air speed"));
    Expression original = parseExpression(before);
    ASSERT_EQ(renamed.layers.size(), original.layers.size());
    EXPECT_EQ(renamed.layers[0], "air speed");
    renamed.layers[0] = "a";
    renamed.layerPositions = original.layerPositions;
    for (std::size_t i = 0; i < renamed.nodes.size(); ++i) renamed.nodes[i].position = original.nodes[i].position;
    EXPECT_EQ(renamed, original);
}

TEST(DerivedLayerScene, TheProblemFinderNamesTheLayerAndTheSetting) {
    Scene scene;
    scene.volumes.resize(3);
    scene.volumes[0].name = "t";
    scene.volumes[0].file = "t.vdb";
    scene.volumes[1].name = "d";
    scene.volumes[1].expression = "t * 2";
    scene.volumes[2].name = "e";
    scene.volumes[2].expression = "d - t";
    EXPECT_FALSE(findDerivedLayerProblem(scene).has_value());
    scene.volumes[2].gridLayer = "d";
    auto problem = findDerivedLayerProblem(scene);
    ASSERT_TRUE(problem.has_value());
    EXPECT_EQ(problem->layer, 2u);
    EXPECT_EQ(problem->field, DerivedLayerProblem::Field::GridLayer);
    EXPECT_EQ(problem->message, "must name a layer read from a file, not derived layer \"d\"");
    scene.volumes[2].gridLayer.clear();
    scene.volumes[1].expression = "t * (2 +";
    problem = findDerivedLayerProblem(scene);
    ASSERT_TRUE(problem.has_value());
    EXPECT_EQ(problem->layer, 1u);
    EXPECT_EQ(problem->field, DerivedLayerProblem::Field::Expression);
    EXPECT_EQ(problem->message, "at character 9: expected a number, a layer name, a function or '(', found end of the expression");
}
