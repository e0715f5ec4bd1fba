#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Scene.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

namespace bauvox::app {

/// What lies under one pixel: the building point of the mesh there and, for every loaded layer,
/// the value its mode computes along that pixel's ray (the maximum for a maximum layer, and so on),
/// in data units. Computed with the CPU reference renderer's equations on the same frame the view
/// shows, so the numbers are exactly those the colours come from.
class ValueProbe {
public:
    struct LayerValue {
        /// Index of the layer in the scene.
        std::size_t sceneIndex = 0;
        std::string name;
        RenderMode mode = RenderMode::Maximum;
        bool visible = true;
        /// False where the ray misses the layer's box (before the mesh) or meets only "no data".
        bool hit = false;
        double value = 0.0;
        std::string unit;
    };
    struct Result {
        /// The building point of the mesh under the pixel, if the ray meets it.
        std::optional<glm::dvec3> meshPoint;
        std::vector<LayerValue> layers;
    };

    /// Prepares probing of @p data (the document's render data) seen with the frame geometry of
    /// @p width x @p height. Every loaded layer whose mode the renderer supports is probed, shown
    /// or not (at most kMaxLayers). @p sceneIndices maps data.scene.volumes to scene indices.
    /// Rebuilds the CPU state (voxel copies, mesh hierarchy) only when the volumes, time steps,
    /// mesh or visible parts changed. @throws Error from prepareFrame.
    void update(const SceneData& data, const std::vector<std::size_t>& sceneIndices, int width, int height);

    /// Probes the pixel whose window position (origin bottom-left, pixel centres at +0.5) is
    /// @p fragX, @p fragY in the frame given to update(). Precondition: update() was called.
    Result probe(float fragX, float fragY) const;

    /// True once update() succeeded.
    bool ready() const noexcept { return prepared_.has_value(); }

    /// Formats @p value for display: 3 significant digits, with @p unit ("0.423 m/s").
    static std::string formatValue(double value, const std::string& unit);

private:
    struct Key {
        std::vector<std::pair<const Volume*, std::size_t>> volumes;
        const Mesh* mesh = nullptr;
        std::vector<std::uint8_t> partVisible;
        bool operator==(const Key&) const = default;
    };
    std::optional<render::ReferenceRenderer::Prepared> prepared_;
    Key key_;
    std::vector<LayerValue> templates_;
};

}  // namespace bauvox::app
