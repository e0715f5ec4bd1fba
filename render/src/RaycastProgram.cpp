#include "RaycastProgram.hpp"

#include "ShaderInterface.hpp"

#include <vector>

namespace bauvox::render {

namespace {

const char* literal(bool b) { return b ? "true" : "false"; }

bool isMasked(const LayerSetup& layer) { return layer.clipMask != 0 || !layer.conditions.empty(); }

/// One layer's contribution to a composite and its operator, in the scene's order (top first).
struct Contribution {
    RgbaOperator op;
    std::string code;
};

/// The contributions' code in the order they are combined (compositionOrder: bottom to top).
std::string composeBottomUp(const std::vector<Contribution>& contributions) {
    std::vector<RgbaOperator> ops;
    for (const Contribution& c : contributions) ops.push_back(c.op);
    std::string code;
    for (std::size_t k : compositionOrder(ops)) code += contributions[k].code;
    return code;
}

/// The interleaved march over the cloud layers @p clouds (indices into the frame's layers).
std::string interleavedClouds(const FrameSetup& frame, const std::vector<int>& clouds) {
    std::string code = "vec4 interleavedClouds(vec3 direction, float tStart, float tEnd) {\n";
    for (int i : clouds) {
        const std::string n = std::to_string(i);
        code += "    Segment s" + n + ";\n    bool p" + n + " = layerSegmentFrom(" + n + ", direction, tStart, tEnd, s" + n + ");\n";
    }
    code += "    float t0 = 3.402823e38, t1 = -3.402823e38;\n";
    for (int i : clouds) {
        const std::string n = std::to_string(i);
        code += "    if (p" + n + ") {\n        t0 = min(t0, s" + n + ".t0);\n        t1 = max(t1, s" + n + ".t1);\n    }\n";
    }
    code += R"(    if (!(t1 > t0)) return vec4(0.0);
    float len = t1 - t0;
    int n = sampleCount(len);
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    for (int k = 0; k < n && transmittance > 1.0 - CLOUD_OPAQUE; ++k) {
        float t, w;
        sampleLayout(t0, len, k, n, t, w);
        Merge c = Merge(vec3(0.0), 0.0, 1.0);
        vec4 x;
)";
    std::vector<Contribution> samples;
    for (int i : clouds) {
        const std::string n = std::to_string(i);
        const LayerSetup& l = frame.layers[static_cast<std::size_t>(i)];
        // A cloud absent at this sample is transparent there: a Porter-Duff operator still applies.
        samples.push_back({l.rgbaOperator, "        x = p" + n + " && t >= s" + n + ".t0 && t <= s" + n + ".t1 ? cloudSample(" + n + ", s" + n +
                                               ", direction, t, w, " + literal(isMasked(l)) + ", " + literal(l.cloudLighting) +
                                               ", false) : vec4(0.0);\n        composePremultiplied(c, x.rgb, x.a, " +
                                               std::string(shader::rgbaOperatorMacro(l.rgbaOperator)) + ");\n"});
    }
    code += composeBottomUp(samples);
    code += R"(        float a = 1.0 - c.transmittance;
        if (a <= 0.0) continue;
        sum += transmittance * (c.weighted / c.alphaSum) * a;
        transmittance *= c.transmittance;
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}

)";
    return code;
}

/// The derived layers' sampling (raycast/layers.glsl declares layerIsDerived and derivedValue):
/// per derived layer i, derivedAt<i>(p) evaluates its expression at building point p with each
/// operand sampled in its own index space, and derivedOperand<i>(p) is that as an operand (NaN outside
/// its box). Prototypes first, so definitions need no dependency order (there are no cycles).
std::string derivedLayers(const FrameSetup& frame) {
    std::string prototypes, definitions;
    std::string isDerived = "false", dispatch;
    for (std::size_t k = 0; k < frame.layers.size(); ++k) {
        const LayerSetup& l = frame.layers[k];
        if (!l.derived()) continue;
        const std::string i = std::to_string(k);
        prototypes += "float derivedAt" + i + "(vec3 p);\nfloat derivedOperand" + i + "(vec3 p);\n";
        std::string body = "float derivedAt" + i + "(vec3 p) {\n";
        for (std::size_t o = 0; o < l.operands.size(); ++o) {
            const int j = l.operands[o];
            const std::string source = std::to_string(j);
            const bool nested = frame.layers[static_cast<std::size_t>(j)].derived();
            body += "    float o" + std::to_string(o) + " = " + (nested ? "derivedOperand" + source + "(p)" : "operandValue(" + source + ", p)") + ";\n";
        }
        const auto leaf = [&](const ExpressionNode& n) {
            const std::string source = std::to_string(l.operands[n.layer]);
            const auto earlier = [&] { return std::to_string(l.earlierOperand(n.layer, stepsBack(n))); };
            switch (n.op) {
                case ExpressionOp::Gradient: return "operandGradient(" + source + ", p)";
                case ExpressionOp::Laplacian: return "operandLaplacian(" + source + ", p)";
                case ExpressionOp::Previous: return "earlierValue(" + earlier() + ", p)";
                case ExpressionOp::Rate: return "rateOfChange(" + source + ", " + earlier() + ", p)";
                case ExpressionOp::Layer:
                case ExpressionOp::Number:
                case ExpressionOp::Negate:
                case ExpressionOp::Add:
                case ExpressionOp::Subtract:
                case ExpressionOp::Multiply:
                case ExpressionOp::Divide:
                case ExpressionOp::Abs:
                case ExpressionOp::Min:
                case ExpressionOp::Max:
                case ExpressionOp::Mask: break;
            }
            return std::string("o").append(std::to_string(n.layer));
        };
        body += "    return " + expressionToGlsl(*l.expression, leaf) + ";\n}\n";
        body += "float derivedOperand" + i + "(vec3 p) {\n    vec3 q;\n    return inOperandBox(" + i + ", p, q) ? derivedAt" + i + "(p) : nanValue();\n}\n";
        definitions += body;
        isDerived += " || i == " + i;
        dispatch += "    if (i == " + i + ") return derivedAt" + i + "((u_layers[" + i + "].indexToBuilding * vec4(q, 1.0)).xyz);\n";
    }
    return prototypes + definitions + "bool layerIsDerived(int i) { return " + isDerived + "; }\n" +
           "float derivedValue(int i, vec3 q) {\n" + dispatch + "    return 0.0;\n}\n\n";
}

/// layerHasContours and contourValue (modes/contours.glsl declares them): per layer with contours,
/// its contour source's value at building point p (a derived source through derivedOperand<j>).
std::string contourLayers(const FrameSetup& frame) {
    std::string has = "false", dispatch;
    for (std::size_t k = 0; k < frame.layers.size(); ++k) {
        const LayerSetup& l = frame.layers[k];
        if (!l.drawn || !l.contours.enabled()) continue;
        const std::string i = std::to_string(k), j = std::to_string(l.contours.source);
        const bool derived = frame.layers[static_cast<std::size_t>(l.contours.source)].derived();
        has += " || i == " + i;
        dispatch += "    if (i == " + i + ") return " + (derived ? "derivedOperand" + j + "(p)" : "operandValue(" + j + ", p)") + ";\n";
    }
    return "bool layerHasContours(int i) { return " + has + "; }\n" + "float contourValue(int i, vec3 p) {\n" + dispatch +
           "    return nanValue();\n}\n\n";
}

/// layerIsBricked (raycast/layers.glsl declares it): constant for a literal index, so a dense
/// layer's sampling compiles to its one texture fetch.
/// layerStreams likewise: only a streamed layer's samples record their bricks.
std::string brickedLayers(const FrameSetup& frame, const std::vector<bool>& bricked, const std::vector<bool>& streamed) {
    std::string isBricked = "false", streams = "false";
    for (std::size_t k = 0; k < frame.layers.size() && k < bricked.size(); ++k) {
        if (bricked[k]) isBricked += " || i == " + std::to_string(k);
        if (bricked[k] && k < streamed.size() && streamed[k]) streams += " || i == " + std::to_string(k);
    }
    return "bool layerIsBricked(int i) { return " + isBricked + "; }\n" + "bool layerStreams(int i) { return " + streams + "; }\n\n";
}

/// layerSkipsCoarse (raycast/layers.glsl declares it): constant for a literal index, so a layer
/// without the coarse skipping level compiles without its checks.
std::string coarseSkippingLayers(const FrameSetup& frame, const std::vector<bool>& coarse) {
    std::string skips = "false";
    for (std::size_t k = 0; k < frame.layers.size() && k < coarse.size(); ++k) {
        if (coarse[k]) skips += " || i == " + std::to_string(k);
    }
    return "bool layerSkipsCoarse(int i) { return " + skips + "; }\n\n";
}

}  // namespace

std::string generateLayerCode(const FrameSetup& frame, const std::vector<bool>& skipEmptySpace, const std::vector<bool>& bricked,
                              const std::vector<bool>& streamed, const std::vector<bool>& coarseSkipping) {
    // The along-ray projections span the whole ray and count in the first segment only; the
    // depth-ordered contributions are marched per segment between translucent surfaces
    // (raycast.frag's main). Each is composed with the layers below it by its operator.
    std::string bounded;
    std::vector<Contribution> contributions;
    std::vector<int> interleaved;
    const auto compose = [](RgbaOperator op, const std::string& value) {
        return Contribution{op, "    compose(m, " + value + ", " + std::string(shader::rgbaOperatorMacro(op)) + ");\n"};
    };
    for (std::size_t k = 0; k < frame.layers.size(); ++k) {
        const LayerSetup& l = frame.layers[k];
        if (!l.drawn) continue;
        const RenderModeTraits& mode = traits(l.mode);
        const std::string i = std::to_string(k);
        const char* masked = literal(isMasked(l));
        const char* skip = literal(k < skipEmptySpace.size() && skipEmptySpace[k]);
        // Each kernel is one GLSL function in raycast.frag; a new kernel must be added here (and to
        // ReferenceRenderer), which -Wswitch-enum enforces.
        switch (mode.bounded) {
            case BoundedKernel::None: break;
            case BoundedKernel::SurfaceCrossing:
                bounded += "    boundedBoundary(" + i + ", direction, tEnd, behind, false, " + masked + ", " + skip + ");\n";
                break;
            case BoundedKernel::OpaqueSurfaceCrossing:
                bounded += "    boundedBoundary(" + i + ", direction, tEnd, behind, true, " + masked + ", " + skip + ");\n";
                break;
            case BoundedKernel::CutPlanes:
                bounded += "    boundedCrossSection(" + i + ", direction, tEnd, behind, " + masked + ");\n";
                break;
        }
        switch (mode.unbounded) {
            case UnboundedKernel::None: break;
            case UnboundedKernel::AlongRay:
                contributions.push_back(compose(l.rgbaOperator, "wholeRay ? alongRayLayer(" + i + ", direction, tEnd, " +
                                                                    std::string(shader::reductionMacro(mode.reduction)) + ", " + masked + ", " + skip +
                                                                    ") : vec4(0.0)"));
                break;
            case UnboundedKernel::TransparentSurfaces:
                contributions.push_back(compose(l.rgbaOperator, "transparentLayer(" + i + ", direction, tStart, tStop, " + masked + ", " + skip + ")"));
                break;
            case UnboundedKernel::Cloud:
                if (frame.compositing == Compositing::Interleaved) {
                    // The clouds marched together are one contribution, merged where the first of them is;
                    // their operators apply among them at every sample.
                    if (interleaved.empty()) contributions.push_back(compose(RgbaOperator::Merge, "interleavedClouds(direction, tStart, tStop)"));
                    interleaved.push_back(static_cast<int>(k));
                } else {
                    contributions.push_back(compose(l.rgbaOperator, "cloudLayer(" + i + ", direction, tStart, tStop, " + masked + ", " +
                                                                        literal(l.cloudLighting) + ", " + skip + ")"));
                }
                break;
        }
    }
    std::string code = brickedLayers(frame, bricked, streamed) + coarseSkippingLayers(frame, coarseSkipping) + derivedLayers(frame) + contourLayers(frame);
    if (!interleaved.empty()) code += interleavedClouds(frame, interleaved);
    code += "void boundedLayers(vec3 direction, inout float tEnd, inout vec3 behind) {\n" + bounded + "}\n\n";
    code += "void segmentLayers(vec3 direction, float tStart, float tStop, float tEnd, bool wholeRay, inout Merge m) {\n" +
            composeBottomUp(contributions) + "}\n";
    return code;
}

}  // namespace bauvox::render
