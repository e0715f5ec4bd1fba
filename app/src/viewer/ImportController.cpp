#include "viewer/ImportController.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <QStringList>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "viewer/BackgroundTask.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/panels/LayerPanels.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

ImportController::ImportController(SceneDocument& document, QObject* parent) : QObject(parent), document_(document) {
    connect(&document_, &SceneDocument::sceneChanged, this, [this] {
        // An undo may bring back a layer whose file is not loaded yet (or the scene named a new one).
        if (!document_.missingVolumes().empty() || document_.missingMesh()) {
            QMetaObject::invokeMethod(this, &ImportController::loadMissingData, Qt::QueuedConnection);
        }
    });
}

ImportController::~ImportController() {
    for (auto& task : tasks_) {
        if (task) {
            task->cancel();
            task->wait();
        }
    }
}

void ImportController::setErrorReporter(std::function<void(const QString&, const QString&)> reporter) { reporter_ = std::move(reporter); }

void ImportController::setDialogParent(QWidget* parent) { dialogParent_ = parent; }

void ImportController::reportError(const QString& title, const QString& message) {
    if (reporter_) reporter_(title, message);
}

bool ImportController::openScene(const fs::path& file) {
    Scene scene;
    try {
        scene = readSceneFile(file);  // small JSON: read at once; the files it names load in the background
    } catch (const Error& e) {
        reportError(tr("Open scene"), QString::fromStdString(e.what()));
        return false;
    }
    document_.reset(std::move(scene), fs::absolute(file).lexically_normal());
    loadMissingData();
    return true;
}

bool ImportController::isWorking() const {
    return std::any_of(tasks_.begin(), tasks_.end(), [](const QPointer<BackgroundTask>& t) { return !t.isNull(); });
}

bool ImportController::isBusy() const {
    return isWorking() || !document_.missingVolumes().empty() || document_.missingMesh().has_value();
}

void ImportController::cancelAll() {
    for (auto& task : tasks_) {
        if (task) task->cancel();
    }
}

void ImportController::track(BackgroundTask* task) {
    std::erase_if(tasks_, [](const QPointer<BackgroundTask>& t) { return t.isNull(); });
    tasks_.emplace_back(task);
    connect(task, &BackgroundTask::finished, this, [this, task] {
        std::erase_if(tasks_, [task](const QPointer<BackgroundTask>& t) { return t.isNull() || t == task; });
        QMetaObject::invokeMethod(this, [this] {
            if (!isBusy()) emit idle();
        }, Qt::QueuedConnection);
    });
    emit taskStarted(task);
}

void ImportController::loadMissingData() {
    if (loading_) {
        loadAgain_ = true;
        return;
    }
    const std::vector<VolumeKey> volumes = document_.missingVolumes();
    const std::optional<fs::path> mesh = document_.missingMesh();
    if (volumes.empty() && !mesh) {
        if (!isBusy()) emit idle();
        return;
    }
    struct Result {
        std::shared_ptr<const Mesh> mesh;
        std::string meshError;
        std::vector<std::pair<VolumeKey, importers::LayerGrid>> loaded;
        std::vector<std::pair<VolumeKey, std::string>> failed;
    };
    auto result = std::make_shared<Result>();
    const auto work = [volumes, mesh, result](const ProgressCallback& progress) {
        const double total = static_cast<double>(volumes.size() + (mesh ? 1 : 0));
        double done = 0.0;
        const auto part = [&](const std::string& stage) -> ProgressCallback {
            return [&, stage](double f, std::string_view) { return progress((done + f) / total, stage); };
        };
        if (mesh) {
            try {
                result->mesh = std::make_shared<const Mesh>(importers::loadMesh(*mesh, {.upAxis = std::nullopt, .progress = part("reading " + mesh->filename().string())}));
            } catch (const Cancelled&) {
                throw;
            } catch (const std::exception& e) {
                result->meshError = e.what();
            }
            done += 1.0;
        }
        for (const VolumeKey& key : volumes) {
            reportProgress(progress, done / total, "reading " + key.file.filename().string());
            try {
                // As `bauvox render` loads a layer: a sparse OpenVDB grid is kept only as bricks.
                result->loaded.emplace_back(key, importers::readLayerGrid(key.file, key.grid, part("reading " + key.file.filename().string())));
            } catch (const Cancelled&) {
                throw;
            } catch (const std::exception& e) {
                result->failed.emplace_back(key, e.what());
            }
            done += 1.0;
        }
    };
    loading_ = true;
    auto* task = new BackgroundTask(tr("Loading the scene's files"), work, dialogParent_);
    track(task);
    const auto handOver = [this, result, volumes, mesh](bool cancelled) {
        if (mesh) {
            if (result->mesh) document_.addMesh(*mesh, result->mesh);
            else document_.setMeshError(*mesh, QString::fromStdString(result->meshError.empty() ? "loading was cancelled" : result->meshError));
        }
        for (auto& [key, grid] : result->loaded) {
            if (grid.bricks) document_.addBricks(key, grid.bricks);
            else document_.addVolume(key, grid.volume);
        }
        for (auto& [key, error] : result->failed) document_.setVolumeError(key, QString::fromStdString(error));
        QStringList errors;
        if (!result->meshError.empty()) errors << QString::fromStdString(result->meshError);
        for (auto& [key, error] : result->failed) errors << QString::fromStdString(error);
        if (cancelled) {
            for (const VolumeKey& key : volumes) {
                if (!document_.volume(key) && !document_.bricks(key) && document_.volumeError(key).isEmpty()) document_.setVolumeError(key, tr("loading was cancelled"));
            }
        }
        if (!errors.isEmpty()) reportError(tr("Loading the scene"), errors.join(QStringLiteral("\n")));
    };
    connect(task, &BackgroundTask::succeeded, this, [handOver] { handOver(false); });
    connect(task, &BackgroundTask::cancelled, this, [handOver] { handOver(true); });
    connect(task, &BackgroundTask::failed, this, [this](const QString& message) { reportError(tr("Loading the scene"), message); });
    connect(task, &BackgroundTask::finished, this, [this] {
        loading_ = false;
        if (loadAgain_) {
            loadAgain_ = false;
            loadMissingData();
        }
    });
}

void ImportController::startImport(const ImportRequest& request) {
    const fs::path file = fs::absolute(request.file).lexically_normal();
    switch (request.kind) {
        case ImportRequest::Kind::BuildingModel: return importModel(request, file);
        case ImportRequest::Kind::Measurement: return importMeasurement(request, file);
        case ImportRequest::Kind::Volume: return importVolume(request, file);
    }
}

void ImportController::importModel(const ImportRequest& request, const fs::path& file) {
        auto mesh = std::make_shared<std::shared_ptr<const Mesh>>();
        const auto upAxis = request.upAxis;
        auto* task = new BackgroundTask(tr("Loading %1").arg(QString::fromStdString(file.filename().string())),
                                        [file, upAxis, mesh](const ProgressCallback& progress) {
                                            *mesh = std::make_shared<const Mesh>(importers::loadMesh(file, {.upAxis = upAxis, .progress = progress}));
                                        },
                                        dialogParent_);
        track(task);
        connect(task, &BackgroundTask::succeeded, this, [this, file, mesh] {
            document_.addMesh(file, *mesh);
            document_.edit(tr("Load building model"), [&](Scene& s) { s.model = ModelSettings{file, {}}; });
            emit modelImported();
        });
        connect(task, &BackgroundTask::failed, this, [this](const QString& m) { reportError(tr("Load building model"), m); });
}

void ImportController::importMeasurement(const ImportRequest& request, const fs::path& file) {
        // Point clouds and georadar become a volume written to a .vdb file (a scene names the
        // files its layers show), by the importers' one measurement-to-volume-file path.
        const fs::path output = fs::absolute(request.output.empty() ? fs::path(file).replace_extension(".vdb") : request.output).lexically_normal();
        auto imported = std::make_shared<importers::MeasurementImport>();
        importers::MeasurementImportOptions options = request.measurement;
        options.resample.box = request.gridBox;
        const importers::VolumeFileTarget target{.file = output, .volumeName = request.layerName, .source = file.string()};
        auto* task = new BackgroundTask(
            tr("Importing %1").arg(QString::fromStdString(file.filename().string())),
            [file, target, options, imported](const ProgressCallback& progress) mutable {
                options.progress = progress;
                *imported = importers::importMeasurementToVolumeFile(file, target, options);
            },
            dialogParent_);
        track(task);
        connect(task, &BackgroundTask::succeeded, this, [this, request, output, imported] {
            QStringList lines;
            for (const std::string& line : imported->report) lines << QString::fromStdString(line);
            addImportedLayer(request, output, imported->volume->name(), {imported->volume, nullptr}, lines.join(QStringLiteral("; ")));
        });
        connect(task, &BackgroundTask::failed, this, [this](const QString& m) { reportError(tr("Import"), m); });
}

void ImportController::addImportedLayer(const ImportRequest& request, const fs::path& file, const std::string& grid,
                                        const importers::LayerGrid& loaded, const QString& report) {
    VolumeLayer layer;
    layer.name = request.layerName;
    layer.file = file;
    layer.grid = grid;
    layer.mode = request.mode;
    QString said = report;
    if (loaded.bricks) {
        document_.addBricks(volumeKeyOf(layer), loaded.bricks);
        const QString kept = tr("kept as bricks (a sparse grid)");
        said = said.isEmpty() ? kept : said + QStringLiteral("; ") + kept;
    } else {
        document_.addVolume(volumeKeyOf(layer), loaded.volume);
    }
    document_.edit(tr("Import %1").arg(QString::fromStdString(layer.name)), [&](Scene& s) { s.volumes.push_back(layer); });
    emit layerImported(document_.scene().volumes.size() - 1, said);
}

void ImportController::importVolume(const ImportRequest& request, const fs::path& file) {
    auto loaded = std::make_shared<importers::LayerGrid>();
    const std::string grid = request.grid;
    const std::optional<Box3> box = request.gridBox;
    auto* task = new BackgroundTask(tr("Importing %1").arg(QString::fromStdString(file.filename().string())),
                                    [file, grid, box, loaded](const ProgressCallback& progress) {
                                        if (box) {
                                            // A chosen box is read densely (the bricked reader spans the whole grid).
                                            loaded->volume = importers::readVolume(file, {.grid = grid, .timeStep = std::nullopt,
                                                                                          .progress = progress, .box = box});
                                        } else {
                                            // As the scene will load it again: a sparse grid stays bricks.
                                            *loaded = importers::readLayerGrid(file, grid, progress);
                                        }
                                    },
                                    dialogParent_);
    track(task);
    connect(task, &BackgroundTask::succeeded, this, [this, request, file, loaded] {
        addImportedLayer(request, file, request.grid, *loaded, QString());
    });
    connect(task, &BackgroundTask::failed, this, [this](const QString& m) { reportError(tr("Import volume"), m); });
}


}  // namespace bauvox::app
