#pragma once

#include <optional>
#include <string>

#include "Arguments.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::app {

/// Command-line overrides of a scene for quick looks (`bauvox render` and `bauvox bench`):
///   --layer NAME        the layer the options below change (needed when the scene has several)
///   --mode MODE         its render mode
///   --threshold V       its surface threshold (data units)
///   --range LO,HI       its transfer-function value range
///   --colormap PRESET   its transfer-function colours (the opacity is kept)
///   --cut AXIS[=POS],.. its cross-section planes, e.g. "x=2.5,z" (local metres; z alone: the middle); others off
///   --step S            the global sample step (metres)
///   --only NAME         shows only this layer (hides the others)
///   --time T            the scene's current time (each layer's unit; frozen layers ignore it)
///   --interpolation I   nearest or linear between time steps
struct SceneOverrides {
    std::optional<std::string> layer, mode, threshold, range, colormap, cut, step, only, time, interpolation;

    /// Consumes the options from @p args.
    static SceneOverrides parse(Arguments& args);
    /// Applies them. @throws UsageError naming the bad option value or unknown layer.
    void apply(Scene& scene) const;
    /// The help text of the options.
    static const char* help();
};

/// Tells on stderr which defaults the scene left open for its visible layers and how they were
/// resolved where a user would otherwise wonder (a cross-section without a cut, an automatic
/// accumulation scale, the time step(s) and blend of a layer with several steps), one "bauvox: ..."
/// line each.
void reportResolvedDefaults(const SceneData& data);

}  // namespace bauvox::app
