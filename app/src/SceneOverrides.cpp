#include "SceneOverrides.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/LayerResolution.hpp"

namespace bauvox::app {

namespace {

double parseNumber(const std::string& text, const char* option) {
    double v = 0.0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || p != text.data() + text.size() || !std::isfinite(v)) {
        throw UsageError(std::string(option) + " wants a number, got \"" + text + "\"");
    }
    return v;
}

}  // namespace

SceneOverrides SceneOverrides::parse(Arguments& args) {
    SceneOverrides o;
    o.layer = args.option("layer");
    o.mode = args.option("mode");
    o.threshold = args.option("threshold");
    o.range = args.option("range");
    o.colormap = args.option("colormap");
    o.cut = args.option("cut");
    o.step = args.option("step");
    o.only = args.option("only");
    o.time = args.option("time");
    o.interpolation = args.option("interpolation");
    return o;
}

const char* SceneOverrides::help() {
    return R"(  --layer NAME        the layer the following options change (needed with several layers)
  --mode MODE         accumulation, maximum, minimum, average, boundary, transparent-boundary,
                      cross-section, transparent-opaque-boundary, cloud
  --threshold V       surface threshold, data units
  --range LO,HI       transfer-function value range, data units
  --colormap PRESET   grayscale, viridis, cool-warm, jet (keeps the opacity)
  --cut AXIS[=POS],.. cross-section planes in local metres, e.g. x=2.5,z (z: through the middle;
                      the others off)
  --step S            sample step along the rays, metres
  --only NAME         show only this layer
  --time T            the scene's current time (seconds, or the step index for files without
                      times; each layer adds its offset, frozen layers keep their step)
  --interpolation I   nearest or linear (blend the two neighbouring steps)
)";
}

void SceneOverrides::apply(Scene& scene) const {
    if (step) {
        scene.render.stepSize = parseNumber(*step, "--step");
        if (scene.render.stepSize <= 0.0) throw UsageError("--step must be positive");
    }
    if (time) {
        const double t = parseNumber(*time, "--time");
        if (!schema::kTimeCurrent.allows(t)) throw UsageError("--time must be within -1e9..1e9");
        scene.time.current = t;
    }
    if (interpolation) {
        if (*interpolation != "nearest" && *interpolation != "linear") {
            throw UsageError("--interpolation wants nearest or linear, got \"" + *interpolation + "\"");
        }
        scene.time.interpolation = *interpolation == "nearest" ? TimeInterpolation::Nearest : TimeInterpolation::Linear;
    }
    if (only) {
        bool found = false;
        for (VolumeLayer& l : scene.volumes) {
            l.visible = l.name == *only;
            found = found || l.visible;
        }
        if (!found) throw UsageError("--only: no layer named \"" + *only + "\"");
    }
    const bool layerOptions = mode || threshold || range || colormap || cut;
    if (!layerOptions) {
        if (layer) throw UsageError("--layer needs one of --mode, --threshold, --range, --colormap, --cut");
        return;
    }
    VolumeLayer* target = nullptr;
    if (layer) {
        for (VolumeLayer& l : scene.volumes) {
            if (l.name == *layer) target = &l;
        }
        if (!target) {
            std::string names;
            for (const VolumeLayer& l : scene.volumes) names += (names.empty() ? "" : ", ") + l.name;
            throw UsageError("no layer named \"" + *layer + "\" (layers: " + names + ")");
        }
    } else if (scene.volumes.size() == 1) {
        target = &scene.volumes[0];
    } else {
        throw UsageError("the scene has " + std::to_string(scene.volumes.size()) + " layers: say which with --layer NAME");
    }
    target->visible = true;
    if (mode) {
        const auto m = renderModeFromName(*mode);
        if (!m) throw UsageError("unknown mode \"" + *mode + "\"");
        target->mode = *m;
    }
    if (threshold) target->surface.threshold = parseNumber(*threshold, "--threshold");
    if (range) {
        const auto comma = range->find(',');
        if (comma == std::string::npos) throw UsageError("--range wants LO,HI");
        const double lo = parseNumber(range->substr(0, comma), "--range");
        const double hi = parseNumber(range->substr(comma + 1), "--range");
        if (!(lo < hi)) throw UsageError("--range wants LO < HI");
        target->valueRange = std::array<double, 2>{lo, hi};
    }
    if (colormap) {
        try {
            const TransferFunction preset = TransferFunction::preset(*colormap);
            target->transferFunction = TransferFunction(preset.colourKnots(), target->transferFunction.opacityKnots());
        } catch (const Error& e) {
            throw UsageError(std::string("--colormap: ") + e.what());
        }
    }
    if (cut) {
        target->cuts = {};
        std::size_t start = 0;
        while (start < cut->size()) {
            const std::size_t end = std::min(cut->find(',', start), cut->size());
            const std::string item = cut->substr(start, end - start);
            const auto eq = item.find('=');
            const std::string axis = item.substr(0, eq);
            if (axis != "x" && axis != "y" && axis != "z") {
                throw UsageError("--cut wants AXIS or AXIS=POSITION items (x, y or z), got \"" + item + "\"");
            }
            // Without a position the plane goes through the middle of the volume.
            const std::optional<double> position =
                eq == std::string::npos ? std::nullopt : std::optional<double>(parseNumber(item.substr(eq + 1), "--cut"));
            target->cuts[static_cast<std::size_t>(axis[0] - 'x')] = CutPlane{true, position};
            start = end + 1;
        }
    }
}

void reportResolvedDefaults(const SceneData& data) {
    for (std::size_t i = 0; i < data.scene.volumes.size() && i < data.volumes.size(); ++i) {
        const VolumeLayer& layer = data.scene.volumes[i];
        if (!layer.visible) continue;
        const ResolvedLayer r = resolveLayer(data, i);
        // A layer kept only as bricks has one step (data.volumes[i] is null then).
        if (data.volumes[i] && data.volumes[i]->timeStepCount() > 1) {
            const Volume& volume = *data.volumes[i];
            const std::string unit(timeUnitSymbol(r.timeUnit));
            if (r.frozen) {
                std::fprintf(stderr, "bauvox: layer \"%s\": frozen at step %zu (t = %g %s)\n", layer.name.c_str(), r.timeStep, r.time,
                             unit.c_str());
            } else if (r.timeBlend > 0.0) {
                std::fprintf(stderr, "bauvox: layer \"%s\": t = %g %s: steps %zu (t = %g) and %zu (t = %g) blended %g : %g\n",
                             layer.name.c_str(), r.time, unit.c_str(), r.timeStep, stepTime(volume, r.timeStep), r.blendStep,
                             stepTime(volume, r.blendStep), 1.0 - r.timeBlend, r.timeBlend);
            } else {
                std::fprintf(stderr, "bauvox: layer \"%s\": t = %g %s: step %zu (t = %g)\n", layer.name.c_str(), r.time, unit.c_str(),
                             r.timeStep, stepTime(volume, r.timeStep));
            }
        }
        if (r.automaticCutAxis) {
            const char axis = static_cast<char>('x' + *r.automaticCutAxis);
            std::fprintf(stderr, "bauvox: layer \"%s\" has no cut plane enabled: cutting it through the middle across its thinnest axis (%c = %g m)\n",
                         layer.name.c_str(), axis, r.cutPosition[*r.automaticCutAxis]);
        }
        if (traits(layer.mode).uses(kSettingAccumulation) && r.accumulationScaleAutomatic) {
            std::fprintf(stderr, "bauvox: layer \"%s\": accumulation scale %g 1/m (automatic: the brightest line along each axis reaches the top of the value range)\n",
                         layer.name.c_str(), r.accumulationScale);
        }
    }
}

}  // namespace bauvox::app
