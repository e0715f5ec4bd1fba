#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Scene.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

namespace bauvox::app {

/// What lies under one pixel: the model part a click there selects, the building point of the
/// nearest opaque surface there and, for every
/// loaded layer, a value in data units: what the layer's mode computes along the pixel's ray for
/// the modes that reduce a ray to one value (the maximum of a maximum layer, and so on), the value
/// at the layer's own hit for boundary and cross-section, and the maximum along the ray for the
/// compositing modes (transparent boundary, cloud). Computed with the CPU reference renderer's
/// equations on the frame the view shows (conditions and clipping included), so the numbers are
/// those the colours come from. Translucent parts (glazing, x-rayed parts) do not end the ray for
/// the values: the values are those of the data behind the pane, while the part is the pane.
class ValueProbe {
public:
    /// What a probed value is.
    enum class Kind {
        AlongRay,         ///< the mode's scalar along the ray (accumulation, maximum, minimum, average)
        AtHit,            ///< sampled where the layer's boundary or cut plane meets the ray
        MaximumAlongRay,  ///< the compositing modes: the largest value along the ray
        Crossings,        ///< transparent-opaque boundary short of its opaque surface: surfaces crossed
    };
    struct LayerValue {
        /// Index of the layer in the scene.
        std::size_t sceneIndex = 0;
        std::string name;
        RenderMode mode = RenderMode::Maximum;
        bool visible = true;
        /// False where the ray misses the layer's box (before the mesh) or meets only "no data".
        bool hit = false;
        double value = 0.0;
        Kind kind = Kind::AlongRay;
        /// Transparent boundaries: how many surfaces the ray crosses.
        int surfaces = 0;
        /// Where the ray meets the layer, building coordinates: its boundary or cut for the bounded
        /// modes, otherwise where it enters the layer's box (none if that lies beyond the ray's end).
        /// Registration picks a layer's local control points here.
        std::optional<glm::dvec3> layerPoint;
        std::string unit;
    };
    struct Result {
        /// The building point of the nearest opaque surface (the mesh or a shown layer's boundary
        /// or cut plane) under the pixel, if the ray meets one.
        std::optional<glm::dvec3> surfacePoint;
        /// The model part (index into Mesh::parts) a click on the pixel selects: the nearest model
        /// surface there, translucent (glazing, an x-rayed part) or opaque, unless a layer's
        /// boundary or cut lies in front of it (ReferenceRenderer::pickPart).
        std::optional<std::size_t> part;
        /// Where the ray meets that part, building coordinates (set with `part`).
        std::optional<glm::dvec3> partPoint;
        /// True when `part` is translucent: the layers' values and surfacePoint are then those of
        /// the ray through it (what a user probing data behind glass asks for), not of the pane.
        bool partTranslucent = false;
        std::vector<LayerValue> layers;

        /// The building point of the surface a click on the pixel selects: where the ray meets the
        /// selected part (on the glass for a translucent pane), else the nearest opaque surface (a
        /// layer's boundary or cut in front of the model). Registration's "Pick on the model".
        std::optional<glm::dvec3> selectedPoint() const { return part && partPoint ? partPoint : surfacePoint; }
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
    /// Bytes of layer gradients the probe's CPU state holds: 0 (it prepares none; for tests).
    std::size_t gradientBytes() const noexcept;

    /// Formats @p value for display: 3 significant digits, with @p unit ("0.423 m/s").
    static std::string formatValue(double value, const std::string& unit);
    /// The probe's line for one layer: "air velocity 0.423 m/s (maximum)", "… –" where nothing is hit.
    static std::string describe(const LayerValue& value);

private:
    struct Key {
        /// Per layer: its volume (or its bricks), time step and blended step (what prepare reads;
        /// the probe prepares no gradients).
        std::vector<std::tuple<const void*, std::size_t, std::size_t>> volumes;
        const Mesh* mesh = nullptr;
        std::vector<std::uint8_t> partVisible;
        /// X-rayed parts go into their own hierarchy (they no longer end rays): a change re-prepares.
        std::vector<std::uint8_t> partXray;
        bool operator==(const Key&) const = default;
    };
    std::optional<render::ReferenceRenderer::Prepared> prepared_;
    Key key_;
    /// Per probed layer: its real mode (the probe frame runs compositing modes as maximum).
    std::vector<RenderMode> realModes_;
    std::vector<LayerValue> templates_;
};

}  // namespace bauvox::app
