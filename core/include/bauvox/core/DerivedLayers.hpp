#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Expression.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/TimeLine.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// How far (grid index units) a point may lie outside an operand's box [0, n - 1] and still be
/// sampled: a derived layer on the same grid as its operand meets the box faces with rounding
/// noise, which must not turn the faces into NaN. Both renderers and the grid evaluation use it.
inline constexpr float kOperandBoxSlack = 1e-3f;

/// The file layer whose grid derived layer @p index of @p scene takes: its grid_layer, else (the
/// first layer its expression reads, followed through derived layers to a file layer).
/// Preconditions: the scene passed parseScene's checks (known names, no cycles).
std::size_t derivedGridSource(const Scene& scene, std::size_t index);

/// The parsed expression of derived layer @p layer (parseExpression of its text).
Expression layerExpression(const VolumeLayer& layer);

/// What is wrong with one derived layer of a scene: the layer, which of its settings, and why
/// ("at character 7: unknown layer \"temp\""; the expression's own errors keep their position).
struct DerivedLayerProblem {
    enum class Field { Expression, GridLayer };
    std::size_t layer = 0;
    Field field = Field::Expression;
    std::string message;
};

/// The first problem of @p scene's derived layers, in layer order, or nullopt: an expression that
/// does not parse, names the layer itself or an unknown layer, takes grad/laplacian/prev/rate of a
/// derived layer; a grid_layer that is unknown or derived; derived layers reading each other in a
/// cycle. The one check the scene file's reader and the viewer's expression field both apply.
std::optional<DerivedLayerProblem> findDerivedLayerProblem(const Scene& scene);

/// Evaluates a scene's derived layers at building points on the CPU, in double precision: each
/// operand sampled trilinearly at its resolved time step(s) (the same as the renderers), NaN
/// outside its box; a derived operand is evaluated at the point in turn (NaN outside its grid's box);
/// grad and laplacian of a file layer as in Derivatives.hpp; prev and rate from its earlierSample.
class DerivedLayerEvaluator {
public:
    /// @p data's file layers must be loaded (data.volumes[i]); derived entries may be null.
    /// @throws Error if grad, laplacian, prev or rate reads a derived layer (parseScene refuses such scenes).
    explicit DerivedLayerEvaluator(const SceneData& data);

    /// The value of derived layer @p index at building point @p p (no box test for the layer itself).
    /// Not thread-safe (the evaluation reuses per-layer buffers).
    double valueAt(std::size_t index, const glm::dvec3& p) const;

private:
    struct Layer {
        const Volume* volume = nullptr;  // the file layer's volume, or the derived layer's grid source's
        std::size_t step = 0, blendStep = 0;
        double blend = 0.0;
        glm::dmat4 buildingToIndex{1.0};
        glm::dvec3 dims{1.0};
        bool derived = false;
        Expression expression;
        std::vector<std::size_t> operands;  // scene index per expression.layers entry
        // Per node of the expression that reads an earlier step (prev, rate): that step, or none.
        std::vector<std::optional<EarlierSample>> earlier;
        // Reused by valueAt; one per layer, since a layer is evaluated at most once on the stack (no cycles).
        mutable std::vector<double> scratch;
    };
    /// What @p node (reading layer @p index; @p earlier its earlier step if it reads one) gives at @p p.
    double operandAt(std::size_t index, const ExpressionNode& node, const std::optional<EarlierSample>& earlier, const glm::dvec3& p) const;
    std::vector<Layer> layers_;
};

/// The unit of derived layer @p index's values, from the units of the layers it reads: negation,
/// abs, min, max, mask, prev and sums or differences of one unit keep it (a number added or
/// multiplied keeps it too); grad(a) is a's unit per metre ("K/m"), laplacian(a) per square metre
/// ("K/m^2"), rate(a) per second ("K/s"; "K/step" when a has no step times). Anything else (a
/// product or quotient of two units, a sum of different ones, an operand without a unit) has no
/// unit bauvox names: "". @p data's file layers must be loaded (volumes or bricks); derived
/// operands are followed.
std::string derivedLayerUnit(const SceneData& data, std::size_t index);

/// Fills data.volumes[i] (and a nullopt placement) for every derived layer of data.scene: its
/// expression evaluated at every sample of its grid (derivedGridSource's, placed where that layer is
/// drawn) at the scene's current time, as float32. The renderers take the layer's defaults (value
/// range, accumulation scale, cut positions) and its lighting normals from it; the values they
/// draw are the expression evaluated at each sample point (GLSL / the reference renderer).
/// @throws LimitError if a grid exceeds the memory limit.
void evaluateDerivedLayers(SceneData& data);

}  // namespace bauvox
