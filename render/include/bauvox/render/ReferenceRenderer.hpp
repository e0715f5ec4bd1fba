#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/Image.hpp"
#include "bauvox/render/FrameSetup.hpp"

namespace bauvox::render {

/// The CPU reference renderer: the GL renderer's equations in plain C++ (no GL), used by tests to
/// check the GL image and by `bauvox render --reference`. The mesh is ray-traced through pixel
/// centres, which is what rasterisation samples; volumes are sampled trilinearly as GL's linear
/// texture filtering does.
class ReferenceRenderer {
public:
    /// The image of @p frame, top row first. Uses every hardware thread.
    Image render(const FrameSetup& frame) const;

    /// Where the primary ray through a pixel meets the mesh.
    struct MeshHit {
        bool hit = false;
        /// Distance from the eye along the (unit) ray; kNoHit when nothing is hit.
        float distance = kNoHit;
        /// Lit colour of the surface (the background colour when nothing is hit).
        glm::vec3 colour{0.0f};
    };

    /// What one layer contributes along one ray segment.
    struct LayerResult {
        /// False when the ray misses the layer's box before tEnd or every sample is NaN.
        bool contributes = false;
        /// The mode's scalar before the transfer function, in data units: the integral (times
        /// accumulationScale) for accumulation, the maximum, minimum or mean otherwise.
        float value = 0.0f;
        /// The transfer function's colour and opacity for `value`.
        glm::vec4 rgba{0.0f};
    };

    /// Per-frame state: the mesh's ray-tracing hierarchy and float copies of the layers' voxels.
    class Prepared {
    public:
        FrameSetup frame;
        std::shared_ptr<const Mesh> mesh;
        /// Drawable triangles (visible parts, not see-through), in hierarchy order.
        std::vector<std::array<std::uint32_t, 3>> triangles;
        /// Bounding-volume hierarchy node: an inner node's children are first and first + 1;
        /// a leaf (count > 0) holds triangles [first, first + count).
        struct Node {
            glm::vec3 lo{0.0f}, hi{0.0f};
            std::uint32_t first = 0, count = 0;
        };
        std::vector<Node> nodes;
        /// Per layer: the shown time step's values as float, x fastest.
        std::vector<std::vector<float>> voxels;

    private:
        friend class ReferenceRenderer;
        void buildHierarchy();
    };

    /// Builds the per-frame state once; pass it to the functions below.
    static Prepared prepare(const FrameSetup& frame);
    /// The mesh along the unit ray eye + t * direction.
    static MeshHit traceMesh(const Prepared& prepared, const glm::vec3& direction);
    /// Layer @p layerIndex along eye + t * direction for t up to @p tEnd.
    static LayerResult integrateLayer(const Prepared& prepared, std::size_t layerIndex,
                                      const glm::vec3& direction, float tEnd);
    /// The final colour of the pixel whose centre is at window position (fragX, fragY).
    static glm::vec3 shadePixel(const Prepared& prepared, float fragX, float fragY);
};

}  // namespace bauvox::render
