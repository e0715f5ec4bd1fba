#include "RaycastProgram.hpp"

#include "ShaderInterface.hpp"

#include <vector>

namespace bauvox::render {

namespace {

const char* literal(bool b) { return b ? "true" : "false"; }

bool isMasked(const LayerSetup& layer) { return layer.clipMask != 0 || !layer.conditions.empty(); }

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
        CloudStep c = CloudStep(vec3(0.0), 0.0, 1.0);
)";
    for (int i : clouds) {
        const std::string n = std::to_string(i);
        const LayerSetup& l = frame.layers[static_cast<std::size_t>(i)];
        code += "        if (p" + n + " && t >= s" + n + ".t0 && t <= s" + n + ".t1) addCloudSample(c, cloudSample(" + n +
                ", s" + n + ", direction, t, w, " + literal(isMasked(l)) + ", " + literal(l.cloudLighting) + ", false));\n";
    }
    code += R"(        float a = 1.0 - c.keep;
        if (a <= 0.0) continue;
        sum += transmittance * (c.weighted / c.alphaSum) * a;
        transmittance *= c.keep;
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

/// layerIsBricked (raycast/layers.glsl declares it): constant for a literal index, so a dense
/// layer's sampling compiles to its one texture fetch.
std::string brickedLayers(const FrameSetup& frame, const std::vector<bool>& bricked) {
    std::string isBricked = "false";
    for (std::size_t k = 0; k < frame.layers.size() && k < bricked.size(); ++k) {
        if (bricked[k]) isBricked += " || i == " + std::to_string(k);
    }
    return "bool layerIsBricked(int i) { return " + isBricked + "; }\n\n";
}

}  // namespace

std::string generateLayerCode(const FrameSetup& frame, const std::vector<bool>& skipEmptySpace, const std::vector<bool>& bricked) {
    // The along-ray projections span the whole ray; the depth-ordered contributions are marched per
    // segment between translucent surfaces (raycast.frag's main).
    std::string bounded, projections, depthOrdered;
    std::vector<int> interleaved;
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
                bounded += "    boundedBoundary(" + i + ", direction, tEnd, behind, false, " + masked + ");\n";
                break;
            case BoundedKernel::OpaqueSurfaceCrossing:
                bounded += "    boundedBoundary(" + i + ", direction, tEnd, behind, true, " + masked + ");\n";
                break;
            case BoundedKernel::CutPlanes:
                bounded += "    boundedCrossSection(" + i + ", direction, tEnd, behind, " + masked + ");\n";
                break;
        }
        switch (mode.unbounded) {
            case UnboundedKernel::None: break;
            case UnboundedKernel::AlongRay:
                projections += "    merge(m, alongRayLayer(" + i + ", direction, tEnd, " + std::string(shader::reductionMacro(mode.reduction)) +
                             ", " + masked + ", " + skip + "));\n";
                break;
            case UnboundedKernel::TransparentSurfaces:
                depthOrdered += "    merge(m, transparentLayer(" + i + ", direction, tStart, tEnd, " + masked + "));\n";
                break;
            case UnboundedKernel::Cloud:
                if (frame.compositing == Compositing::Interleaved) {
                    interleaved.push_back(static_cast<int>(k));
                } else {
                    depthOrdered += "    merge(m, cloudLayer(" + i + ", direction, tStart, tEnd, " + masked + ", " +
                                 literal(l.cloudLighting) + ", " + skip + "));\n";
                }
                break;
        }
    }
    std::string code = brickedLayers(frame, bricked) + derivedLayers(frame);
    if (!interleaved.empty()) {
        code += interleavedClouds(frame, interleaved);
        depthOrdered += "    merge(m, interleavedClouds(direction, tStart, tEnd));\n";
    }
    code += "void boundedLayers(vec3 direction, inout float tEnd, inout vec3 behind) {\n" + bounded + "}\n\n";
    code += "void projectionLayers(vec3 direction, float tEnd, inout Merge m) {\n" + projections + "}\n\n";
    code += "void depthOrderedLayers(vec3 direction, float tStart, float tEnd, inout Merge m) {\n" + depthOrdered + "}\n";
    return code;
}

}  // namespace bauvox::render
