#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/Image.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/Gradient.hpp"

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
        /// Index of the hit triangle's part in Mesh::parts (picking); meaningful when hit.
        std::size_t part = 0;
    };

    /// A translucent surface (glazing, an x-rayed part) along a ray: the GL mesh pass's peeled layers.
    struct TranslucentHit {
        float distance = kNoHit;
        /// Lit colour, as an opaque surface there would have.
        glm::vec3 colour{0.0f};
        /// The material's opacity (at most Mesh::kXrayOpacity for an x-rayed part).
        float opacity = 0.0f;
        /// Index of its part in Mesh::parts.
        std::size_t part = 0;
    };

    /// What a click on a pixel selects: the nearest model surface along the ray, translucent or not.
    struct PickedPart {
        bool hit = false;
        /// Distance from the eye along the (unit) ray; kNoHit when nothing is hit.
        float distance = kNoHit;
        /// Index of its part in Mesh::parts; meaningful when hit.
        std::size_t part = 0;
        /// True for glazing and x-rayed parts (peeled surfaces, which do not end the ray).
        bool translucent = false;
    };

    /// What one unbounded layer contributes along one ray up to tEnd.
    struct LayerResult {
        /// False when the ray misses the layer before tEnd or no sample contributes.
        bool contributes = false;
        /// Accumulation, maximum, minimum, average: the mode's scalar before the transfer
        /// function, in data units (the integral times accumulationScale, the extreme, the mean).
        float value = 0.0f;
        /// Colour and opacity (not premultiplied).
        glm::vec4 rgba{0.0f};
        /// Transparent boundaries: how many surfaces were shaded.
        int hits = 0;
    };

    /// Where a bounded layer (boundary, cross-section, the opaque surface of transparent-opaque
    /// boundary) stops the ray.
    struct BoundedHit {
        bool hit = false;
        float distance = kNoHit;
        /// The shaded colour (boundary) or the TF colour of the value (cross-section).
        glm::vec3 colour{0.0f};
        /// Outward unit surface normal in building coordinates (boundary modes).
        glm::vec3 normal{0.0f};
        /// The data value sampled at the hit.
        float value = 0.0f;
    };

    /// The final colour of a pixel and the distance of its nearest opaque surface (mesh or
    /// bounded hit; kNoHit when there is none).
    struct PixelResult {
        glm::vec3 colour{0.0f};
        float distance = kNoHit;
    };

    /// Per-frame state: the mesh's ray-tracing hierarchy and float copies of the layers' voxels.
    class Prepared {
    public:
        FrameSetup frame;
        std::shared_ptr<const Mesh> mesh;
        /// Opaque triangles of visible parts (what ends rays), in hierarchy order.
        std::vector<std::array<std::uint32_t, 3>> triangles;
        /// The part (index into Mesh::parts) of each of `triangles`.
        std::vector<std::uint32_t> triangleParts;
        /// Bounding-volume hierarchy node: an inner node's children are first and first + 1;
        /// a leaf (count > 0) holds triangles [first, first + count).
        struct Node {
            glm::vec3 lo{0.0f}, hi{0.0f};
            std::uint32_t first = 0, count = 0;
        };
        std::vector<Node> nodes;
        /// Translucent triangles of visible parts (glazing, x-rayed parts), their parts and their
        /// own hierarchy.
        std::vector<std::array<std::uint32_t, 3>> translucentTriangles;
        std::vector<std::uint32_t> translucentParts;
        std::vector<Node> translucentNodes;
        /// Per layer: the shown time step's values as float, x fastest.
        std::vector<std::vector<float>> voxels;
        /// Per layer: the values of the step it blends in (LayerSetup::blendStep), else empty.
        std::vector<std::vector<float>> blendVoxels;
        /// Per layer: the index-space gradient of its gradientStep (computeGradient) where the layer needs one, else empty.
        std::vector<std::vector<glm::vec3>> gradients;
        /// Per layer kept only as bricks that needs a gradient: computeBrickedGradient of its bricks
        /// (what the GPU's gradient pool holds), else empty.
        std::vector<BrickedGradient> brickedGradients;

    private:
        friend class ReferenceRenderer;
        void buildHierarchy();
    };

    /// Builds the per-frame state once; pass it to the functions below.
    static Prepared prepare(const FrameSetup& frame);
    /// The mesh along the unit ray eye + t * direction.
    static MeshHit traceMesh(const Prepared& prepared, const glm::vec3& direction);
    /// The translucent surfaces along the unit ray nearer than @p tOpaque (the opaque mesh hit),
    /// nearest first, at most kMaxTranslucentLayers, one per distance.
    static std::vector<TranslucentHit> translucentHits(const Prepared& prepared, const glm::vec3& direction, float tOpaque);
    /// The part a click selects along the unit ray: the nearest translucent surface in front of
    /// both @p opaque (traceMesh's hit on the same ray) and @p tEnd (where a layer's boundary or cut
    /// ends the ray), else @p opaque when it lies at or before @p tEnd; nothing otherwise. The same
    /// surfaces as the peeled layers the image shows, so a glazed window or an x-rayed wall is
    /// selected, not what lies behind it.
    static PickedPart pickPart(const Prepared& prepared, const glm::vec3& direction, const MeshHit& opaque, float tEnd);
    /// The unbounded contribution of layer @p layerIndex along eye + t * direction for t in
    /// [@p tStart, @p tEnd] (for transparent-opaque boundary: its transparent surface). Bounded-only
    /// modes (boundary, cross-section) contribute nothing here.
    static LayerResult integrateLayer(const Prepared& prepared, std::size_t layerIndex,
                                      const glm::vec3& direction, float tEnd, float tStart = 0.0f);
    /// The hit of a bounded layer before @p tEnd. With @p refine false the threshold crossing is
    /// not interpolated (the first sample at or above it), to measure what refinement gains.
    static BoundedHit boundedHit(const Prepared& prepared, std::size_t layerIndex, const glm::vec3& direction,
                                 float tEnd, bool refine = true);
    /// Every cloud layer composited together in depth order (Compositing::Interleaved).
    static LayerResult interleavedClouds(const Prepared& prepared, const glm::vec3& direction, float tEnd, float tStart = 0.0f);
    /// The pixel whose centre is at window position (fragX, fragY).
    static PixelResult tracePixel(const Prepared& prepared, float fragX, float fragY);
    /// tracePixel's colour.
    static glm::vec3 shadePixel(const Prepared& prepared, float fragX, float fragY) {
        return tracePixel(prepared, fragX, fragY).colour;
    }
};

}  // namespace bauvox::render
