#include "viewer/SceneDocument.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include <QUndoCommand>

#include <glm/matrix.hpp>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"

namespace bauvox::app {

namespace {

/// Edits closer together than this with the same key merge into one undo step.
constexpr auto kMergeWindow = std::chrono::milliseconds(1200);

/// The undo command id shared by all mergeable scene edits (Qt merges only equal ids).
constexpr int kMergeableId = 0x5ce7e;

}  // namespace

/// One undo step: the scene before and after an edit (Scenes are small value types, so whole
/// snapshots are simpler and safer than per-field inverse operations).
class SceneEditCommand : public QUndoCommand {
public:
    SceneEditCommand(SceneDocument& document, Scene before, Scene after, const QString& text, QString mergeKey)
        : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)),
          mergeKey_(std::move(mergeKey)) {}

    void undo() override { document_.applyFromUndo(before_); }
    void redo() override {
        // QUndoStack::push calls redo(); the document already holds `after_` then, and applying
        // it again is harmless (an equal scene emits no extra change).
        document_.applyFromUndo(after_);
    }
    int id() const override { return mergeKey_.isEmpty() ? -1 : kMergeableId; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = static_cast<const SceneEditCommand*>(other);
        if (!document_.mergeAllowed_ || o->mergeKey_ != mergeKey_) return false;
        after_ = o->after_;
        return true;
    }

private:
    SceneDocument& document_;
    Scene before_;
    Scene after_;
    QString mergeKey_;
};

VolumeKey volumeKeyOf(const VolumeLayer& layer) { return {layer.file.lexically_normal(), layer.grid}; }

SceneDocument::SceneDocument(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this, [this] { emitModifiedIfChanged(); });
}

SceneDocument::~SceneDocument() {
    // The commands refer to this document; drop them before the members they use go away.
    undo_.clear();
}

bool SceneDocument::isModified() const { return cameraModified_ || restoredUnsaved_ || !undo_.isClean(); }

void SceneDocument::emitModifiedIfChanged() {
    const bool modified = isModified();
    if (modified != lastModified_) {
        lastModified_ = modified;
        emit modifiedChanged(modified);
    }
}

void SceneDocument::reset(Scene scene, std::filesystem::path file) {
    undo_.clear();
    scene_ = std::move(scene);
    ++contentRevision_;
    filePath_ = std::move(file);
    cameraModified_ = false;
    restoredUnsaved_ = false;
    lastMergeKey_.clear();
    // Keep only the loaded files the new scene refers to.
    std::set<VolumeKey> used;
    for (const VolumeLayer& layer : scene_.volumes) used.insert(volumeKeyOf(layer));
    std::erase_if(volumes_, [&](const auto& entry) { return !used.count(entry.first); });
    std::erase_if(bricks_, [&](const auto& entry) { return !used.count(entry.first); });
    volumeErrors_.clear();
    meshErrors_.clear();
    const std::filesystem::path model = scene_.model ? scene_.model->file.lexically_normal() : std::filesystem::path();
    std::erase_if(meshes_, [&](const auto& entry) { return entry.first != model; });
    undo_.setClean();
    lastModified_ = !isModified();  // force the signal so windows update their title
    emitModifiedIfChanged();
    emit documentReset();
    emit sceneChanged(false);
    emit dataChanged();
}

bool SceneDocument::edit(const QString& text, const std::function<void(Scene&)>& change, const QString& mergeKey,
                         bool interactive) {
    Scene next = scene_;
    change(next);
    if (next == scene_) return false;
    const auto now = std::chrono::steady_clock::now();
    const bool merge = !mergeKey.isEmpty() && mergeKey == lastMergeKey_ && now - lastEditTime_ < kMergeWindow;
    Scene before = scene_;
    scene_ = next;
    ++contentRevision_;
    lastEditTime_ = now;
    mergeAllowed_ = merge;  // consulted by SceneEditCommand::mergeWith during push
    undo_.push(new SceneEditCommand(*this, std::move(before), std::move(next), text, mergeKey));
    mergeAllowed_ = false;
    lastMergeKey_ = mergeKey;
    emit sceneChanged(interactive);
    emitModifiedIfChanged();
    return true;
}

bool SceneDocument::editLayer(std::size_t index, const QString& text, const std::function<void(VolumeLayer&)>& change,
                              const QString& mergeKey, bool interactive) {
    if (index >= scene_.volumes.size()) return false;
    return edit(
        text, [&](Scene& s) { change(s.volumes[index]); }, mergeKey.isEmpty() ? QString() : mergeKey + "@" + QString::number(index),
        interactive);
}

void SceneDocument::applyFromUndo(const Scene& scene) {
    if (scene == scene_) return;
    // Undo/redo restores parameters, not the view: keep the camera the user has now.
    const std::optional<Camera> camera = scene_.camera;
    scene_ = scene;
    scene_.camera = camera;
    ++contentRevision_;
    lastMergeKey_.clear();
    emit sceneChanged(false);
    emitModifiedIfChanged();
}

void SceneDocument::setCamera(const Camera& camera) {
    if (scene_.camera && *scene_.camera == camera) return;
    scene_.camera = camera;
    cameraModified_ = true;
    emit cameraChanged();
    emit sceneChanged(true);
    emitModifiedIfChanged();
}

void SceneDocument::markUnsaved() {
    restoredUnsaved_ = true;
    emitModifiedIfChanged();
}

void SceneDocument::save(const std::filesystem::path& file) {
    writeSceneFile(scene_, file);
    filePath_ = file;
    cameraModified_ = false;
    restoredUnsaved_ = false;
    undo_.setClean();
    lastModified_ = !isModified();
    emitModifiedIfChanged();
}

std::shared_ptr<const Volume> SceneDocument::volume(const VolumeKey& key) const {
    const auto it = volumes_.find(key);
    return it == volumes_.end() ? nullptr : it->second;
}

std::shared_ptr<const BrickedVolume> SceneDocument::bricks(const VolumeKey& key) const {
    const auto it = bricks_.find(key);
    return it == bricks_.end() ? nullptr : it->second;
}

std::shared_ptr<const BrickedVolume> SceneDocument::layerBricks(std::size_t index) const {
    if (index >= scene_.volumes.size() || scene_.volumes[index].derived()) return nullptr;
    return bricks(volumeKeyOf(scene_.volumes[index]));
}

std::optional<LayerGridInfo> SceneDocument::layerGrid(std::size_t index) const {
    LayerGridInfo info;
    if (const auto v = layerVolume(index)) {
        info.dims = v->dims();
        info.spacing = v->spacing();
        info.scalarType = v->scalarType();
        info.unit = v->unit();
        info.timeStepCount = v->timeStepCount();
        info.localBounds = v->localBounds();
        return info;
    }
    const auto b = layerBricks(index);
    if (!b) return std::nullopt;
    info.dims = b->dims();
    info.spacing = b->spacing();
    info.scalarType = b->scalarType();
    info.unit = b->unit();
    info.timeStepCount = 1;
    info.localBounds = b->localBounds();
    info.bricked = true;
    info.storedBricks = b->storedBrickCount();
    info.storedBytes = b->storedBytes();
    return info;
}

ValueRange SceneDocument::layerDataRange(std::size_t index) const {
    if (const auto v = layerVolume(index)) return dataRange(*v, layerTimeStep(index));
    if (const auto b = layerBricks(index)) return b->valueRange();
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}

std::shared_ptr<const Volume> SceneDocument::layerVolume(std::size_t index) const {
    if (index >= scene_.volumes.size()) return nullptr;
    if (!scene_.volumes[index].derived()) return volume(volumeKeyOf(scene_.volumes[index]));
    const DerivedLayers& derived = derivedLayers();
    return index < derived.volumes.size() ? derived.volumes[index] : nullptr;
}

std::optional<std::size_t> SceneDocument::derivedGridLayer(std::size_t index) const {
    if (index >= scene_.volumes.size() || !scene_.volumes[index].derived()) return std::nullopt;
    // Evaluated means the expression and its grid_layer passed the scene's checks.
    const DerivedLayers& derived = derivedLayers();
    if (index >= derived.volumes.size() || !derived.volumes[index]) return std::nullopt;
    return derivedGridSource(scene_, index);
}

QString SceneDocument::layerError(std::size_t index) const {
    if (index >= scene_.volumes.size()) return {};
    const VolumeLayer& layer = scene_.volumes[index];
    if (!layer.derived()) return volumeError(volumeKeyOf(layer));
    return derivedLayers().error;
}

const SceneDocument::DerivedLayers& SceneDocument::derivedLayers() const {
    // Asked for every layer of every frame: the signature below is built only after a change.
    if (derivedCheckedAt_ == contentRevision_) return derived_;
    derivedCheckedAt_ = contentRevision_;
    // What the evaluation depends on: every layer's name, expression, grid choice and, for file
    // layers, the loaded volume and its placement. Not the time: as for `bauvox render`, a
    // derived layer's defaults and normals come from one evaluation, its drawn values from the
    // renderers at every frame.
    std::ostringstream key;
    bool derivedAny = false, allLoaded = true;
    QString failed;
    for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
        const VolumeLayer& layer = scene_.volumes[i];
        key << layer.name << '\x1f' << layer.expression << '\x1f' << layer.gridLayer << '\x1f';
        if (layer.derived()) {
            derivedAny = true;
            continue;
        }
        const auto v = volume(volumeKeyOf(layer));
        const auto b = bricks(volumeKeyOf(layer));
        if (!v && !b) {
            allLoaded = false;
            if (const QString e = volumeError(volumeKeyOf(layer)); !e.isEmpty() && failed.isEmpty()) {
                failed = tr("layer \"%1\" failed to load, so the expression cannot be evaluated").arg(QString::fromStdString(layer.name));
            }
        }
        key << v.get() << '\x1f' << b.get() << '\x1f';
        const glm::dmat4 placement = scene_.volumes[i].transform * layerLocalToBuilding(i);
        for (int c = 0; c < 4; ++c) key << placement[c][0] << ',' << placement[c][1] << ',' << placement[c][2] << ',' << placement[c][3] << ';';
        key << '\x1e';
    }
    if (!derivedAny || !allLoaded) {
        // Nothing to evaluate yet (or ever): no cache to keep.
        derived_ = DerivedLayers{{}, {}, failed};
        return derived_;
    }
    if (derived_.signature == key.str()) return derived_;
    derived_ = DerivedLayers{key.str(), {}, {}};
    SceneData data;
    data.scene = scene_;
    for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
        data.volumes.push_back(scene_.volumes[i].derived() ? nullptr : volume(volumeKeyOf(scene_.volumes[i])));
        // Operands kept only as bricks go along so that evaluateDerivedLayers refuses them by name.
        data.bricks.push_back(scene_.volumes[i].derived() ? nullptr : bricks(volumeKeyOf(scene_.volumes[i])));
        data.placements.push_back(scene_.volumes[i].derived() ? std::nullopt : registeredPlacement(i));
    }
    try {
        evaluateDerivedLayers(data);
        for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
            derived_.volumes.push_back(scene_.volumes[i].derived() ? data.volumes[i] : nullptr);
        }
    } catch (const Error& e) {
        // An edit the scene file's checks would refuse (an operand renamed or removed), or a grid
        // over the memory limit: reported on the layer, the rest of the scene still draws.
        derived_.error = QString::fromStdString(e.what());
    }
    return derived_;
}

std::shared_ptr<const Mesh> SceneDocument::mesh() const {
    if (!scene_.model) return nullptr;
    const auto it = meshes_.find(scene_.model->file.lexically_normal());
    return it == meshes_.end() ? nullptr : it->second;
}

ValueRange SceneDocument::dataRange(const Volume& volume, std::size_t step) const {
    if (step < volume.timeStepCount()) return volume.valueRange(step);
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}

std::optional<glm::dmat4> SceneDocument::registeredPlacement(std::size_t index) const {
    if (index >= scene_.volumes.size() || !scene_.volumes[index].registration) return std::nullopt;
    try {
        return registration::estimateLocalToBuilding(*scene_.volumes[index].registration);
    } catch (const Error&) {
        // Reported by registrationError(); the file's placement is shown meanwhile.
        return std::nullopt;
    }
}

std::optional<ResolvedLayer> SceneDocument::resolvedLayer(std::size_t index) const {
    if (const auto v = layerVolume(index)) return resolveLayer(scene_.volumes[index], *v, registeredPlacement(index), scene_.time);
    if (const auto b = layerBricks(index)) return resolveLayer(scene_.volumes[index], *b, registeredPlacement(index), scene_.time);
    return std::nullopt;
}

std::array<double, 2> SceneDocument::layerValueRange(std::size_t index) const {
    if (const auto r = resolvedLayer(index)) return r->valueRange;
    if (index < scene_.volumes.size() && scene_.volumes[index].valueRange) return *scene_.volumes[index].valueRange;
    return {0.0, 1.0};
}

std::size_t SceneDocument::layerTimeStep(std::size_t index) const {
    const auto r = resolvedLayer(index);
    return r ? r->timeStep : 0;
}

glm::dmat4 SceneDocument::layerLocalToBuilding(std::size_t index) const {
    if (const auto v = layerVolume(index)) return registeredPlacement(index).value_or(v->localToBuilding());
    if (const auto b = layerBricks(index)) return registeredPlacement(index).value_or(b->localToBuilding());
    return glm::dmat4(1.0);
}

QString SceneDocument::registrationError(std::size_t index) const {
    if (index >= scene_.volumes.size() || !scene_.volumes[index].registration) return {};
    try {
        registration::estimateLocalToBuilding(*scene_.volumes[index].registration);
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

Box3 SceneDocument::bounds() const {
    Box3 box;
    if (const auto m = mesh()) box.extend(m->bounds());
    for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
        if (const auto b = layerBounds(i)) box.extend(*b);
    }
    return box;
}

Box3 SceneDocument::visibleBounds() const {
    Box3 box;
    if (const auto m = mesh()) box.extend(m->bounds());
    for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
        if (!scene_.volumes[i].visible) continue;
        if (const auto b = layerBounds(i)) box.extend(*b);
    }
    return box;
}

std::optional<Box3> SceneDocument::layerBounds(std::size_t index) const {
    const auto grid = layerGrid(index);
    if (!grid) return std::nullopt;
    return grid->localBounds.transformed(scene_.volumes[index].transform * layerLocalToBuilding(index));
}

QString SceneDocument::volumeError(const VolumeKey& key) const {
    const auto it = volumeErrors_.find(key);
    return it == volumeErrors_.end() ? QString() : it->second;
}

QString SceneDocument::meshError() const {
    if (!scene_.model) return {};
    const auto it = meshErrors_.find(scene_.model->file.lexically_normal());
    return it == meshErrors_.end() ? QString() : it->second;
}

void SceneDocument::addVolume(const VolumeKey& key, std::shared_ptr<const Volume> volume) {
    volumes_[key] = std::move(volume);
    bricks_.erase(key);
    volumeErrors_.erase(key);
    ++contentRevision_;
    emit dataChanged();
}

void SceneDocument::addBricks(const VolumeKey& key, std::shared_ptr<const BrickedVolume> bricks) {
    bricks_[key] = std::move(bricks);
    volumes_.erase(key);
    volumeErrors_.erase(key);
    ++contentRevision_;
    emit dataChanged();
}

void SceneDocument::addMesh(const std::filesystem::path& file, std::shared_ptr<const Mesh> mesh) {
    meshes_[file.lexically_normal()] = std::move(mesh);
    meshErrors_.erase(file.lexically_normal());
    emit dataChanged();
}

void SceneDocument::setVolumeError(const VolumeKey& key, const QString& error) {
    volumeErrors_[key] = error;
    ++contentRevision_;
    emit dataChanged();
}

void SceneDocument::setMeshError(const std::filesystem::path& file, const QString& error) {
    meshErrors_[file.lexically_normal()] = error;
    emit dataChanged();
}

std::vector<VolumeKey> SceneDocument::missingVolumes() const {
    std::vector<VolumeKey> out;
    for (const VolumeLayer& layer : scene_.volumes) {
        if (layer.derived()) continue;  // evaluated from the others, not read (layerVolume)
        const VolumeKey key = volumeKeyOf(layer);
        if (volumes_.count(key) || bricks_.count(key) || volumeErrors_.count(key)) continue;
        if (std::find(out.begin(), out.end(), key) == out.end()) out.push_back(key);
    }
    return out;
}

std::optional<std::filesystem::path> SceneDocument::missingMesh() const {
    if (!scene_.model) return std::nullopt;
    const auto file = scene_.model->file.lexically_normal();
    if (meshes_.count(file) || meshErrors_.count(file)) return std::nullopt;
    return file;
}

SceneData SceneDocument::renderData(std::vector<std::size_t>* layerIndices) const {
    SceneData data;
    data.scene = scene_;
    data.scene.volumes.clear();
    data.mesh = mesh();
    if (layerIndices) layerIndices->clear();
    for (std::size_t i = 0; i < scene_.volumes.size(); ++i) {
        const VolumeLayer& layer = scene_.volumes[i];
        const auto v = layerVolume(i);
        const auto b = v ? nullptr : layerBricks(i);
        if (!v && !b) continue;
        data.scene.volumes.push_back(layer);
        data.volumes.push_back(v);
        data.bricks.push_back(b);
        data.placements.push_back(registeredPlacement(i));
        if (layerIndices) layerIndices->push_back(i);
    }
    // A condition on a layer whose file is still loading (or failed) cannot be evaluated: it is
    // left out until that layer is there, rather than failing the whole frame.
    for (VolumeLayer& layer : data.scene.volumes) {
        std::erase_if(layer.conditions, [&](const LayerCondition& c) {
            return std::none_of(data.scene.volumes.begin(), data.scene.volumes.end(),
                                [&](const VolumeLayer& other) { return other.name == c.layer; });
        });
    }
    return data;
}

}  // namespace bauvox::app
