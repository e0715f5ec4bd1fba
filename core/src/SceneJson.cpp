#include "bauvox/core/SceneJson.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Expression.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/TextFile.hpp"

namespace bauvox {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

/// Every reader error names the JSON path of the offending value (bauvox/core/JsonNode.hpp).
using Node = JsonNode;

fs::path resolvePath(const Node& node, const fs::path& base) {
    const std::string text = node.string();
    if (text.empty()) node.fail("file path is empty");
    fs::path p(text);
    if (p.is_relative()) p = base / p;
    return p.lexically_normal();
}

std::string relativePath(const fs::path& file, const fs::path& base) {
    if (file.is_relative() || base.empty()) return file.generic_string();
    const fs::path absBase = fs::absolute(base).lexically_normal();
    const fs::path rel = file.lexically_normal().lexically_relative(absBase);
    return rel.empty() ? file.generic_string() : rel.generic_string();
}

std::string joinNames(std::span<const std::string_view> names) {
    std::string out;
    for (auto n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
}

// ---------------------------------------------------------------- reading

TransferFunction parseTransferFunction(const Node& node) {
    node.allowOnly({"preset", "colour", "opacity"});
    const auto preset = node.find("preset");
    const auto colour = node.find("colour");
    const auto opacity = node.find("opacity");
    if (preset && colour) node.fail("give either \"preset\" or \"colour\", not both");
    if (!preset && !colour) node.fail("needs a \"preset\" or \"colour\" knots");

    std::vector<ColourKnot> colourKnots;
    std::vector<OpacityKnot> opacityKnots{{0.0, 0.0}, {1.0, 1.0}};
    if (preset) {
        const std::string name = preset->string();
        const auto names = TransferFunction::presetNames();
        if (std::find(names.begin(), names.end(), name) == names.end()) {
            preset->fail("unknown preset \"" + name + "\" (known: " + joinNames(names) + ")");
        }
        colourKnots = TransferFunction::preset(name).colourKnots();
    } else {
        for (const Node& k : colour->elements(1)) {
            const auto v = k.numbers(4);
            colourKnots.push_back({v[0], {v[1], v[2], v[3]}});
        }
    }
    if (opacity) {
        opacityKnots.clear();
        for (const Node& k : opacity->elements(1)) {
            const auto v = k.numbers(2);
            opacityKnots.push_back({v[0], v[1]});
        }
    }
    try {
        return TransferFunction(std::move(colourKnots), std::move(opacityKnots));
    } catch (const SceneError&) {
        throw;
    } catch (const Error& e) {
        node.fail(e.what());
    }
}

glm::dmat4 parseMatrix(const Node& node) {
    const auto v = node.numbers(16);
    glm::dmat4 m;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m[c][r] = v[static_cast<std::size_t>(r * 4 + c)];  // row-major in JSON
    }
    if (!isInvertibleAffine(m)) node.fail("must be an invertible affine matrix (row-major, last row 0 0 0 1)");
    return m;
}

/// The value of a bounded scene number (SceneSchema.hpp), checked against its range.
double readField(const Node& node, const schema::NumberField& field) {
    if (field.integer) return static_cast<double>(node.integer(static_cast<long long>(field.min), static_cast<long long>(field.max)));
    const double v = field.minExclusive ? node.number() : node.number(field.min, field.max);
    if (field.minExclusive && !(v > field.min)) node.fail(field.min == 0.0 ? "must be positive" : "must be above " + std::to_string(field.min));
    if (field.minExclusive && v > field.max) {
        std::ostringstream why;
        why << "must be at most " << field.max << (field.unit.empty() ? "" : " ") << field.unit << ", got " << v;
        node.fail(why.str());
    }
    if (!field.allows(v)) {
        std::ostringstream why;
        why << "must be 0 (automatic) or at least " << field.smallestNonZero << ' ' << field.unit;
        node.fail(why.str());
    }
    return v;
}

/// Material keys, shared by surfaces and the model's material.
void parseMaterialKeys(const Node& node, Material& m) {
    if (auto n = node.find("colour")) {
        m.colour = n->vec3();
        for (int i = 0; i < 3; ++i) {
            if (m.colour[i] < 0.0 || m.colour[i] > 1.0) n->fail("components must be in [0, 1]");
        }
    }
    if (auto n = node.find("opacity")) m.opacity = readField(*n, schema::kMaterialOpacity);
    if (auto n = node.find("ambient")) m.ambient = readField(*n, schema::kMaterialAmbient);
    if (auto n = node.find("diffuse")) m.diffuse = readField(*n, schema::kMaterialDiffuse);
    if (auto n = node.find("specular")) m.specular = readField(*n, schema::kMaterialSpecular);
    if (auto n = node.find("shininess")) m.shininess = readField(*n, schema::kMaterialShininess);
}

SurfaceSettings parseSurface(const Node& node) {
    node.allowOnly({"threshold", "colour", "opacity", "ambient", "diffuse", "specular", "shininess"});
    SurfaceSettings s;
    if (auto n = node.find("threshold")) s.threshold = n->number();
    parseMaterialKeys(node, s.material);
    return s;
}

std::array<CutPlane, 3> parseCuts(const Node& node) {
    node.allowOnly({"x", "y", "z"});
    std::array<CutPlane, 3> cuts;
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        if (auto n = node.find(axes[a])) {
            n->allowOnly({"enabled", "position"});
            CutPlane& c = cuts[static_cast<std::size_t>(a)];
            c.enabled = true;
            if (auto e = n->find("enabled")) c.enabled = e->boolean();
            if (auto p = n->find("position")) c.position = p->number();
        }
    }
    return cuts;
}

std::vector<LayerCondition> parseConditions(const Node& node) {
    std::vector<LayerCondition> out;
    for (const Node& e : node.elements()) {
        e.allowOnly({"layer", "range", "outside"});
        LayerCondition c;
        c.layer = e.at("layer").string();
        const Node range = e.at("range");
        const auto v = range.numbers(2);
        if (!(v[0] <= v[1])) range.fail("must be [min, max] with min <= max");
        c.min = v[0];
        c.max = v[1];
        if (auto o = e.find("outside")) {
            const std::string what = o->string();
            if (what != "hide" && what != "show") o->fail("must be \"hide\" or \"show\", got \"" + what + "\"");
            c.passOutside = what == "show";
        }
        out.push_back(std::move(c));
    }
    return out;
}

ContourSettings parseContours(const Node& node) {
    node.allowOnly({"layer", "step", "base", "width_px", "colour"});
    ContourSettings c;
    if (auto n = node.find("layer")) {
        c.layer = n->string();
        if (c.layer.empty()) n->fail("must not be empty (leave \"layer\" out to contour this layer)");
    }
    c.step = readField(node.at("step"), schema::kContourStep);
    if (auto n = node.find("base")) c.base = n->number();
    if (auto n = node.find("width_px")) c.widthPx = readField(*n, schema::kContourWidth);
    if (auto n = node.find("colour")) {
        const auto components = n->elements();
        if (components.size() != 3 && components.size() != 4) n->fail("must be [r, g, b] or [r, g, b, a]");
        for (std::size_t k = 0; k < components.size(); ++k) c.colour[static_cast<int>(k)] = components[k].number(0.0, 1.0);
        if (components.size() == 3) c.colour.a = 1.0;
    }
    return c;
}

glm::dvec3 parseNonZero(const Node& node) {
    const glm::dvec3 v = node.vec3();
    if (glm::length(v) < 1e-12) node.fail("must not be the zero vector");
    return v;
}

std::vector<std::string> parseNames(const Node& node) {
    std::vector<std::string> out;
    for (const Node& e : node.elements()) out.push_back(e.string());
    return out;
}

void parseBoxCorners(const Node& node, glm::dvec3& lo, glm::dvec3& hi) {
    lo = node.at("min").vec3();
    hi = node.at("max").vec3();
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) node.fail("needs min < max on every axis");
}

Clipping parseClipping(const Node& node) {
    node.allowOnly({"planes", "box"});
    Clipping clipping;
    if (auto planes = node.find("planes")) {
        for (const Node& e : planes->elements()) {
            e.allowOnly({"enabled", "point", "normal", "model", "layers"});
            ClipPlane p;
            if (auto n = e.find("enabled")) p.enabled = n->boolean();
            p.point = e.at("point").vec3();
            p.normal = parseNonZero(e.at("normal"));
            if (auto n = e.find("model")) p.clipsModel = n->boolean();
            if (auto n = e.find("layers")) p.layers = parseNames(*n);
            clipping.planes.push_back(std::move(p));
        }
    }
    if (auto box = node.find("box")) {
        box->allowOnly({"enabled", "min", "max", "remove", "model", "layers"});
        ClipBox b;
        if (auto n = box->find("enabled")) b.enabled = n->boolean();
        parseBoxCorners(*box, b.min, b.max);
        if (auto n = box->find("remove")) {
            const std::string what = n->string();
            if (what != "inside" && what != "outside") n->fail("must be \"inside\" or \"outside\", got \"" + what + "\"");
            b.removeInside = what == "inside";
        }
        if (auto n = box->find("model")) b.clipsModel = n->boolean();
        if (auto n = box->find("layers")) b.layers = parseNames(*n);
        clipping.box = std::move(b);
    }
    return clipping;
}

LayerRegistration parseRegistrationNode(const Node& node) {
    node.allowOnly({"model", "control_points"});
    LayerRegistration registration;
    if (auto n = node.find("model")) {
        const std::string name = n->string();
        const auto model = registrationModelFromName(name);
        if (!model) {
            std::vector<std::string_view> names;
            for (RegistrationModel m : allRegistrationModels()) names.push_back(registrationModelName(m));
            n->fail("unknown model \"" + name + "\" (known: " + joinNames(names) + ")");
        }
        registration.model = *model;
    }
    const Node points = node.at("control_points");
    const std::size_t needed = minimumControlPoints(registration.model);
    const auto elements = points.elements();
    if (elements.size() < needed) {
        points.fail("the " + std::string(registrationModelName(registration.model)) + " model needs at least " +
                    std::to_string(needed) + " control points, got " + std::to_string(elements.size()));
    }
    std::set<std::string> names;
    for (const Node& e : elements) {
        e.allowOnly({"name", "local", "building"});
        ControlPoint point;
        const Node name = e.at("name");
        point.name = name.string();
        if (point.name.empty()) name.fail("must not be empty");
        if (!names.insert(point.name).second) name.fail("duplicate control point name \"" + point.name + "\"");
        point.local = e.at("local").vec3();
        point.building = e.at("building").vec3();
        registration.points.push_back(std::move(point));
    }
    return registration;
}

LayerTime parseLayerTime(const Node& node) {
    node.allowOnly({"offset", "frozen"});
    LayerTime time;
    if (auto n = node.find("offset")) time.offset = readField(*n, schema::kTimeOffset);
    if (auto n = node.find("frozen")) time.frozenStep = static_cast<std::size_t>(readField(*n, schema::kFrozenStep));
    return time;
}

SceneTime parseSceneTime(const Node& node) {
    node.allowOnly({"current", "interpolation"});
    SceneTime time;
    if (auto n = node.find("current")) time.current = readField(*n, schema::kTimeCurrent);
    if (auto n = node.find("interpolation")) {
        const std::string what = n->string();
        if (what != "nearest" && what != "linear") n->fail("must be \"nearest\" or \"linear\", got \"" + what + "\"");
        time.interpolation = what == "nearest" ? TimeInterpolation::Nearest : TimeInterpolation::Linear;
    }
    return time;
}

VolumeLayer parseLayer(const Node& node, const fs::path& base) {
    node.allowOnly({"name", "file", "expression", "grid_layer", "grid", "time", "time_step", "visible", "mode", "value_range", "transfer_function",
                    "transform", "accumulation", "surface", "opaque_surface", "max_hits", "cross_section", "cloud",
                    "operator", "subset", "conditions", "registration", "contours"});
    VolumeLayer layer;
    const Node name = node.at("name");
    layer.name = name.string();
    if (layer.name.empty()) name.fail("must not be empty");
    const auto file = node.find("file");
    const auto expression = node.find("expression");
    if (file && expression) node.fail("give either \"file\" or \"expression\", not both");
    if (expression) {
        layer.expression = expression->string();
        if (layer.expression.find_first_not_of(" \t\r\n") == std::string::npos) expression->fail("at character 1: the expression is empty");
        // Its operands bring their own files, grids, times and placements; a derived layer has none of its own.
        for (const char* key : {"grid", "time", "time_step", "registration", "transform"}) {
            if (auto n = node.find(key)) n->fail("a derived layer (\"expression\") has no " + std::string(key) + " of its own: its operands have theirs");
        }
        if (auto n = node.find("grid_layer")) {
            layer.gridLayer = n->string();
            if (layer.gridLayer.empty()) n->fail("must not be empty");
        }
    } else {
        if (auto n = node.find("grid_layer")) n->fail("only a derived layer (\"expression\") takes its grid from another layer");
        if (!file) node.fail("needs a \"file\" or an \"expression\"");
        layer.file = resolvePath(*file, base);
    }
    if (auto n = node.find("grid")) layer.grid = n->string();
    if (auto n = node.find("time")) layer.time = parseLayerTime(*n);
    // Older scenes chose one step per layer: that is a layer frozen at it.
    if (auto n = node.find("time_step")) {
        if (layer.time.frozenStep) n->fail("give either \"time_step\" or \"time\": {\"frozen\": ...}, not both");
        layer.time.frozenStep = static_cast<std::size_t>(readField(*n, schema::kTimeStep));
    }
    if (auto n = node.find("visible")) layer.visible = n->boolean();
    if (auto n = node.find("mode")) {
        const std::string mode = n->string();
        const auto parsed = renderModeFromName(mode);
        if (!parsed) {
            std::vector<std::string_view> names;
            for (RenderMode m : allRenderModes()) names.push_back(renderModeName(m));
            n->fail("unknown mode \"" + mode + "\" (known: " + joinNames(names) + ")");
        }
        layer.mode = *parsed;
    }
    if (auto n = node.find("value_range")) {
        const auto v = n->numbers(2);
        if (!(v[0] < v[1])) n->fail("must be [min, max] with min < max");
        layer.valueRange = std::array<double, 2>{v[0], v[1]};
    }
    if (auto n = node.find("transfer_function")) layer.transferFunction = parseTransferFunction(*n);
    if (auto n = node.find("transform")) layer.transform = parseMatrix(*n);
    if (auto n = node.find("accumulation")) {
        n->allowOnly({"scale"});
        if (auto s = n->find("scale")) layer.accumulation.scale = readField(*s, schema::kAccumulationScale);
    }
    if (auto n = node.find("surface")) layer.surface = parseSurface(*n);
    if (auto n = node.find("opaque_surface")) layer.opaqueSurface = parseSurface(*n);
    if (auto n = node.find("max_hits")) layer.maxHits = static_cast<int>(readField(*n, schema::kMaxHits));
    if (auto n = node.find("cross_section")) layer.cuts = parseCuts(*n);
    if (auto n = node.find("cloud")) {
        n->allowOnly({"lighting", "reference_step"});
        if (auto l = n->find("lighting")) layer.cloud.lighting = l->boolean();
        if (auto r = n->find("reference_step")) layer.cloud.referenceStep = readField(*r, schema::kCloudReferenceStep);
    }
    if (auto n = node.find("operator")) {
        const std::string op = n->string();
        const auto parsed = rgbaOperatorFromName(op);
        if (!parsed) {
            std::vector<std::string_view> names;
            for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) names.push_back(t.name);
            n->fail("unknown operator \"" + op + "\" (known: " + joinNames(names) + ")");
        }
        layer.rgbaOperator = *parsed;
    }
    if (auto n = node.find("subset")) {
        n->allowOnly({"min", "max"});
        SubsetBox box;
        parseBoxCorners(*n, box.min, box.max);
        layer.subset = box;
    }
    if (auto n = node.find("conditions")) layer.conditions = parseConditions(*n);
    if (auto n = node.find("contours")) layer.contours = parseContours(*n);
    if (auto n = node.find("registration")) layer.registration = parseRegistrationNode(*n);
    return layer;
}

Camera parseCamera(const Node& node) {
    node.allowOnly({"position", "target", "up", "fov_y_deg", "near", "far"});
    Camera camera;
    camera.position = node.at("position").vec3();
    camera.target = node.at("target").vec3();
    if (auto n = node.find("up")) camera.up = n->vec3();
    if (auto n = node.find("fov_y_deg")) camera.fovYDegrees = readField(*n, schema::kFovY);
    if (auto n = node.find("near")) camera.nearPlane = n->number();
    if (auto n = node.find("far")) camera.farPlane = n->number();
    const glm::dvec3 forward = camera.target - camera.position;
    if (glm::length(forward) < 1e-9) node.at("target").fail("must differ from the position");
    if (glm::length(glm::cross(forward, camera.up)) < 1e-9 * glm::length(forward) * glm::length(camera.up)) {
        node.fail("\"up\" must not be zero or parallel to the view direction");
    }
    if (!(camera.nearPlane > 0.0 && camera.nearPlane < camera.farPlane)) node.fail("needs 0 < near < far");
    return camera;
}

/// A camera view (keyframe or fly-to target) from @p node's position, target, up and fov_y_deg.
CameraView parseView(const Node& node) {
    CameraView view;
    view.position = node.at("position").vec3();
    view.target = node.at("target").vec3();
    if (auto n = node.find("up")) view.up = n->vec3();
    if (auto n = node.find("fov_y_deg")) view.fovYDegrees = readField(*n, schema::kFovY);
    const glm::dvec3 forward = view.target - view.position;
    if (glm::length(forward) < 1e-9) node.at("target").fail("must differ from the position");
    if (glm::length(glm::cross(forward, view.up)) < 1e-9 * glm::length(forward) * glm::length(view.up)) {
        node.fail("\"up\" must not be zero or parallel to the view direction");
    }
    return view;
}

/// The "at" times of @p keys must increase strictly (each key names its own moment).
void checkIncreasing(const std::vector<Node>& nodes, const std::vector<double>& times) {
    for (std::size_t i = 1; i < times.size(); ++i) {
        if (!(times[i] > times[i - 1])) {
            nodes[i].at("at").fail("keyframe times must increase: " + Node::format(times[i]) + " s follows " + Node::format(times[i - 1]) + " s");
        }
    }
}

std::vector<ValueKeyframe> parseValueKeys(const Node& node, double lo, double hi) {
    std::vector<ValueKeyframe> keys;
    std::vector<double> times;
    const auto nodes = node.elements(1);
    for (const Node& e : nodes) {
        e.allowOnly({"at", "value"});
        ValueKeyframe k;
        k.at = readField(e.at("at"), schema::kKeyframeTime);
        k.value = e.at("value").number(lo, hi);
        keys.push_back(k);
        times.push_back(k.at);
    }
    checkIncreasing(nodes, times);
    return keys;
}

Animation parseAnimation(const Node& node) {
    node.allowOnly({"fps", "duration", "frames", "camera", "actions", "time", "opacity"});
    Animation animation;
    if (auto n = node.find("fps")) animation.fps = static_cast<int>(readField(*n, schema::kAnimationFps));
    const auto duration = node.find("duration");
    const auto frames = node.find("frames");
    if (duration && frames) node.fail("give either \"duration\" or \"frames\", not both");
    if (!duration && !frames) node.fail("needs the video's length: \"duration\" (seconds) or \"frames\"");
    if (frames) animation.frameCount = static_cast<long long>(readField(*frames, schema::kAnimationFrames));
    if (duration) {
        animation.duration = readField(*duration, schema::kAnimationDuration);
        try {
            animation = withFps(animation, animation.fps);
        } catch (const SceneError&) {
            throw;
        } catch (const Error& e) {
            duration->fail(e.what());
        }
    }
    if (auto n = node.find("camera")) {
        const auto nodes = n->elements(1);
        std::vector<double> times;
        for (const Node& e : nodes) {
            e.allowOnly({"at", "position", "target", "up", "fov_y_deg"});
            CameraKeyframe k;
            k.at = readField(e.at("at"), schema::kKeyframeTime);
            k.view = parseView(e);
            animation.camera.push_back(k);
            times.push_back(k.at);
        }
        checkIncreasing(nodes, times);
    }
    if (auto n = node.find("actions")) {
        for (const Node& e : n->elements()) {
            const Node kind = e.at("action");
            const std::string name = kind.string();
            CameraAction action;
            if (name == "orbit") {
                e.allowOnly({"action", "start", "end", "degrees"});
                action.kind = CameraActionKind::Orbit;
                if (auto d = e.find("degrees")) action.degrees = d->number(-36000.0, 36000.0);
            } else if (name == "fly_to") {
                e.allowOnly({"action", "start", "end", "position", "target", "up", "fov_y_deg"});
                action.kind = CameraActionKind::FlyTo;
                action.view = parseView(e);
            } else {
                kind.fail("unknown action \"" + name + "\" (known: orbit, fly_to)");
            }
            action.start = readField(e.at("start"), schema::kKeyframeTime);
            const Node end = e.at("end");
            action.end = readField(end, schema::kKeyframeTime);
            if (!(action.end > action.start)) end.fail("must be after start (" + Node::format(action.start) + " s)");
            animation.actions.push_back(action);
        }
    }
    if (auto n = node.find("time")) animation.time = parseValueKeys(*n, schema::kTimeCurrent.min, schema::kTimeCurrent.max);
    if (auto n = node.find("opacity")) {
        std::set<std::string> layers;
        for (const Node& e : n->elements()) {
            e.allowOnly({"layer", "keys"});
            LayerOpacityTrack track;
            const Node layer = e.at("layer");
            track.layer = layer.string();
            if (!layers.insert(track.layer).second) layer.fail("a second opacity track for layer \"" + track.layer + "\"");
            track.keys = parseValueKeys(e.at("keys"), 0.0, 1.0);
            animation.opacity.push_back(std::move(track));
        }
    }
    return animation;
}

Light parseLight(const Node& node) {
    node.allowOnly({"direction", "ambient", "diffuse", "headlight"});
    Light light;
    if (auto n = node.find("direction")) {
        light.direction = n->vec3();
        if (glm::length(light.direction) < 1e-12) n->fail("must not be the zero vector");
    }
    if (auto n = node.find("ambient")) light.ambient = readField(*n, schema::kLightAmbient);
    if (auto n = node.find("diffuse")) light.diffuse = readField(*n, schema::kLightDiffuse);
    if (auto n = node.find("headlight")) light.headlight = n->boolean();
    return light;
}

RenderSettings parseRender(const Node& node) {
    node.allowOnly({"size", "step", "background", "compositing", "gpu_memory_mb"});
    RenderSettings render;
    if (auto n = node.find("size")) {
        const auto items = n->elements();
        if (items.size() != 2) n->fail("expected [width, height]");
        render.width = static_cast<int>(readField(items[0], schema::kRenderWidth));
        render.height = static_cast<int>(readField(items[1], schema::kRenderHeight));
    }
    if (auto n = node.find("step")) render.stepSize = readField(*n, schema::kRenderStep);
    if (auto n = node.find("background")) {
        render.background = n->vec3();
        for (int i = 0; i < 3; ++i) {
            if (render.background[i] < 0.0 || render.background[i] > 1.0) n->fail("components must be in [0, 1]");
        }
    }
    if (auto n = node.find("compositing")) {
        const std::string what = n->string();
        if (what != "merge" && what != "interleaved") n->fail("must be \"merge\" or \"interleaved\", got \"" + what + "\"");
        render.compositing = what == "merge" ? Compositing::Merge : Compositing::Interleaved;
    }
    if (auto n = node.find("gpu_memory_mb")) render.gpuMemoryMb = static_cast<int>(readField(*n, schema::kRenderGpuMemory));
    return render;
}

/// Conditions and clips name layers: each name must exist (conditions: another layer).
void checkLayerReferences(const Node& root, const Scene& scene) {
    std::set<std::string> names;
    for (const VolumeLayer& l : scene.volumes) names.insert(l.name);
    const auto known = [&](const std::string& n) { return n == "*" || names.count(n) > 0; };
    if (auto volumes = root.find("volumes")) {
        const auto layers = volumes->elements();
        for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
            const auto& conditions = scene.volumes[i].conditions;
            for (std::size_t c = 0; c < conditions.size(); ++c) {
                const Node ref = layers[i].at("conditions").elements()[c].at("layer");
                if (conditions[c].layer == scene.volumes[i].name) ref.fail("a layer cannot be conditioned on itself");
                if (conditions[c].layer == "*" || !names.count(conditions[c].layer)) {
                    ref.fail("unknown layer \"" + conditions[c].layer + "\"");
                }
            }
            const auto& contours = scene.volumes[i].contours;
            if (contours && !contours->layer.empty() && !names.count(contours->layer)) {
                layers[i].at("contours").at("layer").fail("unknown layer \"" + contours->layer + "\"");
            }
        }
    }
    if (scene.animation && !scene.animation->opacity.empty()) {
        const auto tracks = root.at("animation").at("opacity").elements();
        for (std::size_t t = 0; t < scene.animation->opacity.size(); ++t) {
            const std::string& name = scene.animation->opacity[t].layer;
            if (!names.count(name)) tracks[t].at("layer").fail("unknown layer \"" + name + "\"");
        }
    }
    if (auto clipping = root.find("clipping")) {
        if (auto planes = clipping->find("planes")) {
            const auto nodes = planes->elements();
            for (std::size_t p = 0; p < scene.clipping.planes.size(); ++p) {
                for (std::size_t k = 0; k < scene.clipping.planes[p].layers.size(); ++k) {
                    if (!known(scene.clipping.planes[p].layers[k])) {
                        nodes[p].at("layers").elements()[k].fail("unknown layer \"" + scene.clipping.planes[p].layers[k] + "\"");
                    }
                }
            }
        }
        if (scene.clipping.box) {
            for (std::size_t k = 0; k < scene.clipping.box->layers.size(); ++k) {
                if (!known(scene.clipping.box->layers[k])) {
                    clipping->at("box").at("layers").elements()[k].fail("unknown layer \"" + scene.clipping.box->layers[k] + "\"");
                }
            }
        }
    }
}

/// Derived layers (findDerivedLayerProblem), reported at the setting's JSON path.
void checkDerivedLayers(const Node& root, const Scene& scene) {
    const auto problem = findDerivedLayerProblem(scene);
    if (!problem) return;
    const Node layer = root.at("volumes").elements().at(problem->layer);
    switch (problem->field) {
        case DerivedLayerProblem::Field::Expression:
            layer.at("expression").fail(problem->message + " (in " + quoteForMessage(scene.volumes[problem->layer].expression) + ")");
        case DerivedLayerProblem::Field::GridLayer: layer.at("grid_layer").fail(problem->message);
    }
}

// ---------------------------------------------------------------- writing

ordered_json toJson(const glm::dvec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

ordered_json toJson(const TransferFunction& tf) {
    ordered_json out = ordered_json::object();
    const std::string preset = tf.presetName();
    if (!preset.empty()) {
        out["preset"] = preset;
    } else {
        ordered_json colour = ordered_json::array();
        for (const ColourKnot& k : tf.colourKnots()) colour.push_back({k.position, k.rgb.r, k.rgb.g, k.rgb.b});
        out["colour"] = colour;
    }
    ordered_json opacity = ordered_json::array();
    for (const OpacityKnot& k : tf.opacityKnots()) opacity.push_back({k.position, k.alpha});
    out["opacity"] = opacity;
    return out;
}

ordered_json toJson(const SurfaceSettings& s) {
    ordered_json out = ordered_json::object();
    if (s.threshold) out["threshold"] = *s.threshold;
    out["colour"] = toJson(s.material.colour);
    out["opacity"] = s.material.opacity;
    out["ambient"] = s.material.ambient;
    out["diffuse"] = s.material.diffuse;
    out["specular"] = s.material.specular;
    out["shininess"] = s.material.shininess;
    return out;
}

ordered_json boxToJson(const glm::dvec3& lo, const glm::dvec3& hi) { return {{"min", toJson(lo)}, {"max", toJson(hi)}}; }

ordered_json toJson(const LayerRegistration& registration) {
    ordered_json points = ordered_json::array();
    for (const ControlPoint& p : registration.points) {
        points.push_back({{"name", p.name}, {"local", toJson(p.local)}, {"building", toJson(p.building)}});
    }
    return {{"model", std::string(registrationModelName(registration.model))}, {"control_points", points}};
}

ordered_json toJson(const VolumeLayer& layer, const fs::path& base) {
    ordered_json out = ordered_json::object();
    out["name"] = layer.name;
    if (layer.derived()) {
        out["expression"] = layer.expression;
        if (!layer.gridLayer.empty()) out["grid_layer"] = layer.gridLayer;
    } else {
        out["file"] = relativePath(layer.file, base);
    }
    if (!layer.grid.empty()) out["grid"] = layer.grid;
    if (layer.time != LayerTime{}) {
        ordered_json time = ordered_json::object();
        if (layer.time.offset != 0.0) time["offset"] = layer.time.offset;
        if (layer.time.frozenStep) time["frozen"] = *layer.time.frozenStep;
        out["time"] = time;
    }
    out["visible"] = layer.visible;
    out["mode"] = std::string(renderModeName(layer.mode));
    if (layer.valueRange) out["value_range"] = {(*layer.valueRange)[0], (*layer.valueRange)[1]};
    out["transfer_function"] = toJson(layer.transferFunction);
    if (layer.transform != glm::dmat4(1.0)) {
        ordered_json m = ordered_json::array();
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) m.push_back(layer.transform[c][r]);
        }
        out["transform"] = m;
    }
    // Without a scale the accumulation is scaled automatically (resolveLayer), so none is written.
    if (layer.accumulation.scale) out["accumulation"] = {{"scale", *layer.accumulation.scale}};
    // The parameters of the other modes are written when they differ from the defaults, so
    // switching modes keeps them without making every file long.
    const VolumeLayer defaults;
    if (layer.surface != defaults.surface) out["surface"] = toJson(layer.surface);
    if (layer.opaqueSurface != defaults.opaqueSurface) out["opaque_surface"] = toJson(layer.opaqueSurface);
    if (layer.maxHits != defaults.maxHits) out["max_hits"] = layer.maxHits;
    if (layer.rgbaOperator != defaults.rgbaOperator) out["operator"] = std::string(rgbaOperatorName(layer.rgbaOperator));
    if (layer.cuts != defaults.cuts) {
        ordered_json cuts = ordered_json::object();
        const char* axes[3] = {"x", "y", "z"};
        for (std::size_t a = 0; a < 3; ++a) {
            const CutPlane& c = layer.cuts[a];
            if (c == CutPlane{}) continue;
            ordered_json plane = {{"enabled", c.enabled}};
            if (c.position) plane["position"] = *c.position;
            cuts[axes[a]] = plane;
        }
        out["cross_section"] = cuts;
    }
    if (layer.cloud != defaults.cloud) {
        out["cloud"] = {{"lighting", layer.cloud.lighting}, {"reference_step", layer.cloud.referenceStep}};
    }
    if (layer.subset) out["subset"] = boxToJson(layer.subset->min, layer.subset->max);
    if (!layer.conditions.empty()) {
        ordered_json conditions = ordered_json::array();
        for (const LayerCondition& c : layer.conditions) {
            conditions.push_back({{"layer", c.layer}, {"range", {c.min, c.max}}, {"outside", c.passOutside ? "show" : "hide"}});
        }
        out["conditions"] = conditions;
    }
    if (layer.contours) {
        const ContourSettings& c = *layer.contours;
        ordered_json contours = ordered_json::object();
        if (!c.layer.empty()) contours["layer"] = c.layer;
        contours["step"] = c.step;
        contours["base"] = c.base;
        contours["width_px"] = c.widthPx;
        contours["colour"] = c.colour.a == 1.0 ? ordered_json::array({c.colour.r, c.colour.g, c.colour.b})
                                               : ordered_json::array({c.colour.r, c.colour.g, c.colour.b, c.colour.a});
        out["contours"] = contours;
    }
    if (layer.registration) out["registration"] = toJson(*layer.registration);
    return out;
}

ordered_json toJson(const CameraView& view) {
    return {{"position", toJson(view.position)}, {"target", toJson(view.target)}, {"up", toJson(view.up)}, {"fov_y_deg", view.fovYDegrees}};
}

ordered_json toJson(const std::vector<ValueKeyframe>& keys) {
    ordered_json out = ordered_json::array();
    for (const ValueKeyframe& k : keys) out.push_back({{"at", k.at}, {"value", k.value}});
    return out;
}

ordered_json toJson(const Animation& animation) {
    ordered_json out = ordered_json::object();
    out["fps"] = animation.fps;
    if (animation.duration) {
        out["duration"] = *animation.duration;
    } else {
        out["frames"] = animation.frameCount;
    }
    if (!animation.camera.empty()) {
        ordered_json keys = ordered_json::array();
        for (const CameraKeyframe& k : animation.camera) {
            ordered_json key = {{"at", k.at}};
            key.update(toJson(k.view));
            keys.push_back(key);
        }
        out["camera"] = keys;
    }
    if (!animation.actions.empty()) {
        ordered_json actions = ordered_json::array();
        for (const CameraAction& a : animation.actions) {
            ordered_json action = ordered_json::object();
            switch (a.kind) {
                case CameraActionKind::Orbit:
                    action = {{"action", "orbit"}, {"start", a.start}, {"end", a.end}, {"degrees", a.degrees}};
                    break;
                case CameraActionKind::FlyTo:
                    action = {{"action", "fly_to"}, {"start", a.start}, {"end", a.end}};
                    action.update(toJson(a.view));
                    break;
            }
            actions.push_back(action);
        }
        out["actions"] = actions;
    }
    if (!animation.time.empty()) out["time"] = toJson(animation.time);
    if (!animation.opacity.empty()) {
        ordered_json tracks = ordered_json::array();
        for (const LayerOpacityTrack& t : animation.opacity) tracks.push_back({{"layer", t.layer}, {"keys", toJson(t.keys)}});
        out["opacity"] = tracks;
    }
    return out;
}

/// Pretty-prints like dump(2), but keeps arrays of plain values on one line ("position": [1, 2, 3])
/// so knots and matrices stay readable.
void format(const ordered_json& value, int indent, std::string& out) {
    const auto flat = [](const ordered_json& a) {
        return std::all_of(a.begin(), a.end(), [](const ordered_json& e) { return e.is_primitive(); });
    };
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    if (value.is_object() && !value.empty()) {
        out += "{\n";
        std::size_t i = 0;
        for (const auto& [key, item] : value.items()) {
            out += pad + ordered_json(key).dump() + ": ";
            format(item, indent + 2, out);
            out += ++i < value.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
    } else if (value.is_array() && !value.empty() && !flat(value)) {
        out += "[\n";
        for (std::size_t i = 0; i < value.size(); ++i) {
            out += pad;
            format(value[i], indent + 2, out);
            out += i + 1 < value.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
    } else if (value.is_array()) {
        out += "[";
        for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + value[i].dump();
        out += "]";
    } else {
        out += value.dump();
    }
}

/// A document's format version: an integer this build reads (1 .. @p supported).
void checkFormatVersion(const Node& version, int supported) {
    const long long v = version.integer(1, 1'000'000);
    if (v > supported) {
        version.fail("format version " + std::to_string(v) + " is newer than this bauvox reads (" + std::to_string(supported) + ")");
    }
}

}  // namespace

Scene parseScene(std::string_view text, const fs::path& baseDirectory) {
    const json document = parseJsonDocument(text);
    const Node root(document, "");
    root.allowOnly({"bauvox_scene", "name", "model", "volumes", "camera", "light", "clipping", "render", "time", "animation"});
    checkFormatVersion(root.at("bauvox_scene"), kSceneFormatVersion);
    Scene scene;
    if (auto n = root.find("name")) scene.name = n->string();
    if (auto n = root.find("model")) {
        n->allowOnly({"file", "hidden_parts", "xray_parts", "material"});
        ModelSettings model;
        model.file = resolvePath(n->at("file"), baseDirectory);
        if (auto h = n->find("hidden_parts")) model.hiddenParts = parseNames(*h);
        if (auto x = n->find("xray_parts")) model.xrayParts = parseNames(*x);
        if (auto m = n->find("material")) {
            m->allowOnly({"colour", "ambient", "diffuse", "specular", "shininess"});
            parseMaterialKeys(*m, model.material);
            model.overrideColour = m->find("colour").has_value();
        }
        scene.model = std::move(model);
    }
    if (auto n = root.find("volumes")) {
        std::set<std::string> names;
        for (const Node& e : n->elements()) {
            VolumeLayer layer = parseLayer(e, baseDirectory);
            if (!names.insert(layer.name).second) e.at("name").fail("duplicate layer name \"" + layer.name + "\"");
            scene.volumes.push_back(std::move(layer));
        }
    }
    if (auto n = root.find("camera")) scene.camera = parseCamera(*n);
    if (auto n = root.find("light")) scene.light = parseLight(*n);
    if (auto n = root.find("clipping")) scene.clipping = parseClipping(*n);
    if (auto n = root.find("render")) scene.render = parseRender(*n);
    if (auto n = root.find("time")) scene.time = parseSceneTime(*n);
    if (auto n = root.find("animation")) scene.animation = parseAnimation(*n);
    checkLayerReferences(root, scene);
    checkDerivedLayers(root, scene);
    return scene;
}

std::string sceneToJson(const Scene& scene, const fs::path& baseDirectory) {
    ordered_json out = ordered_json::object();
    out["bauvox_scene"] = kSceneFormatVersion;
    if (!scene.name.empty()) out["name"] = scene.name;
    if (scene.model) {
        ordered_json model = ordered_json::object();
        model["file"] = relativePath(scene.model->file, baseDirectory);
        if (!scene.model->hiddenParts.empty()) model["hidden_parts"] = scene.model->hiddenParts;
        if (!scene.model->xrayParts.empty()) model["xray_parts"] = scene.model->xrayParts;
        const Material& m = scene.model->material;
        if (m != ModelSettings{}.material || scene.model->overrideColour) {
            ordered_json material = ordered_json::object();
            if (scene.model->overrideColour) material["colour"] = toJson(m.colour);
            material["ambient"] = m.ambient;
            material["diffuse"] = m.diffuse;
            material["specular"] = m.specular;
            material["shininess"] = m.shininess;
            model["material"] = material;
        }
        out["model"] = model;
    }
    ordered_json volumes = ordered_json::array();
    for (const VolumeLayer& layer : scene.volumes) volumes.push_back(toJson(layer, baseDirectory));
    out["volumes"] = volumes;
    if (scene.camera) {
        const Camera& c = *scene.camera;
        out["camera"] = {{"position", toJson(c.position)}, {"target", toJson(c.target)}, {"up", toJson(c.up)},
                         {"fov_y_deg", c.fovYDegrees}, {"near", c.nearPlane}, {"far", c.farPlane}};
    }
    out["light"] = {{"direction", toJson(scene.light.direction)}, {"ambient", scene.light.ambient},
                    {"diffuse", scene.light.diffuse}, {"headlight", scene.light.headlight}};
    if (scene.clipping != Clipping{}) {
        ordered_json clipping = ordered_json::object();
        if (!scene.clipping.planes.empty()) {
            ordered_json planes = ordered_json::array();
            for (const ClipPlane& p : scene.clipping.planes) {
                planes.push_back({{"enabled", p.enabled}, {"point", toJson(p.point)}, {"normal", toJson(p.normal)},
                                  {"model", p.clipsModel}, {"layers", p.layers}});
            }
            clipping["planes"] = planes;
        }
        if (const auto& b = scene.clipping.box) {
            clipping["box"] = {{"enabled", b->enabled}, {"min", toJson(b->min)}, {"max", toJson(b->max)},
                               {"remove", b->removeInside ? "inside" : "outside"}, {"model", b->clipsModel},
                               {"layers", b->layers}};
        }
        out["clipping"] = clipping;
    }
    out["render"] = {{"size", {scene.render.width, scene.render.height}}, {"step", scene.render.stepSize},
                     {"background", toJson(scene.render.background)},
                     {"compositing", scene.render.compositing == Compositing::Merge ? "merge" : "interleaved"}};
    if (scene.render.gpuMemoryMb) out["render"]["gpu_memory_mb"] = *scene.render.gpuMemoryMb;
    if (scene.time != SceneTime{}) {
        out["time"] = {{"current", scene.time.current},
                       {"interpolation", scene.time.interpolation == TimeInterpolation::Nearest ? "nearest" : "linear"}};
    }
    if (scene.animation) out["animation"] = toJson(*scene.animation);
    std::string text;
    format(out, 0, text);
    return text + "\n";
}

LayerRegistration parseRegistration(std::string_view text) {
    const json document = parseJsonDocument(text);
    return parseRegistrationNode(Node(document, ""));
}

std::string registrationToJson(const LayerRegistration& registration) {
    std::string text;
    format(toJson(registration), 0, text);
    return text + "\n";
}

Scene readSceneFile(const fs::path& file) {
    const std::string text = readSmallTextFile(file, "scene file");
    try {
        return parseScene(text, fs::absolute(file).parent_path());
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

void writeSceneFile(const Scene& scene, const fs::path& file) {
    const std::string text = sceneToJson(scene, fs::absolute(file).parent_path());
    writeFileAtomically(file, [&](std::ostream& out) { out << text; });
}

TransferFunction parseColourTable(std::string_view text) {
    const json document = parseJsonDocument(text);
    const Node root(document, "");
    root.allowOnly({"bauvox_colour_table", "transfer_function"});
    checkFormatVersion(root.at("bauvox_colour_table"), kColourTableFormatVersion);
    return parseTransferFunction(root.at("transfer_function"));
}

std::string colourTableToJson(const TransferFunction& tf) {
    ordered_json out = ordered_json::object();
    out["bauvox_colour_table"] = kColourTableFormatVersion;
    out["transfer_function"] = toJson(tf);
    std::string text;
    format(out, 0, text);
    return text + "\n";
}

TransferFunction readColourTableFile(const fs::path& file) {
    const std::string text = readSmallTextFile(file, "colour table");
    try {
        return parseColourTable(text);
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

void writeColourTableFile(const TransferFunction& tf, const fs::path& file) {
    const std::string text = colourTableToJson(tf);
    writeFileAtomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace bauvox
