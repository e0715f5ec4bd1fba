// viewer_tour OUTDIR: drives the viewer through the tasks of docs/viewer.md on the bundled sample
// scene, the way a user does them (tree, panels, keys), and saves a picture of the window after
// each one into OUTDIR (scripts/make-docs-images.sh runs it under a virtual X server). Not a test:
// the tests check the same paths; this makes the pictures a person looks at.

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPushButton>
#include <QSaveFile>
#include <QStatusBar>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTest>
#include <QLineEdit>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>

#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/samples/Samples.hpp"
#include "viewer/MainWindow.hpp"
#include "viewer/PanelArea.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/SceneTree.hpp"
#include "viewer/panels/ClippingPanel.hpp"
#include "viewer/panels/ColourPanel.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/panels/ModePanels.hpp"
#include "viewer/panels/ModelPanel.hpp"
#include "viewer/panels/RegistrationPanel.hpp"
#include "viewer/widgets/NumberSlider.hpp"
#include "viewer/widgets/TransferFunctionEditor.hpp"

using namespace bauvox;
using app::ParameterGroup;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "viewer_tour: %s\n", what.c_str());
    std::exit(1);
}

class Tour {
public:
    Tour(app::MainWindow& window, fs::path out) : window_(window), out_(std::move(out)) {}

    void waitIdle() {
        if (!QTest::qWaitFor([&] { return !window_.isBusy(); }, 300000)) fail("background work did not finish");
    }

    /// Lets the view draw its full-quality frame, then saves the window.
    void shoot(const std::string& name) {
        waitIdle();
        QTest::qWait(400);  // past the still timer: full quality
        window_.view()->update();
        QTest::qWait(50);
        const QImage image = window_.grabWindow();
        const QString file = QString::fromStdString((out_ / (name + ".png")).string());
        QSaveFile f(file);
        if (!f.open(QIODevice::WriteOnly) || !image.save(&f, "PNG") || !f.commit()) fail("cannot write " + file.toStdString());
        std::printf("%s\n", file.toLocal8Bit().constData());
    }

    template <class Panel> Panel* select(ParameterGroup group, std::size_t layer = 0) {
        if (!window_.tree()->selectGroup(group, layer)) fail("no group in the tree");
        QCoreApplication::processEvents();
        auto* panel = qobject_cast<Panel*>(window_.panels()->currentPanel());
        if (!panel) fail("unexpected panel");
        return panel;
    }

    /// Rests the mouse over the view at fractions (fx, fy) of its size: the status bar reads the values there.
    void hover(double fx, double fy) {
        app::RenderView* view = window_.view();
        const QPointF p(view->width() * fx, view->height() * fy);
        QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
        QCoreApplication::sendEvent(view, &move);
        QTest::qWait(150);
    }

    std::size_t layer(const std::string& name) {
        const auto& layers = window_.document().scene().volumes;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            if (layers[i].name == name) return i;
        }
        fail("no layer " + name);
    }

private:
    app::MainWindow& window_;
    fs::path out_;
};

void chooseMode(QComboBox* combo, RenderMode mode) {
    for (int i = 0; i < combo->count(); ++i) {
        if (combo->itemData(i, Qt::UserRole).toInt() == static_cast<int>(mode)) combo->setCurrentIndex(i);
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: viewer_tour OUTDIR\n");
        return 2;
    }
    QSurfaceFormat format;
    format.setVersion(4, 5);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    QStandardPaths::setTestModeEnabled(true);
    QApplication application(argc, argv);
    const fs::path out = fs::absolute(argv[1]);
    fs::create_directories(out);
    const fs::path samples = fs::temp_directory_path() / ("bauvox-tour-" + std::to_string(QCoreApplication::applicationPid()));
    try {
        samples::writeSamples(samples);
    } catch (const Error& e) {
        fail(e.what());
    }

    app::MainWindow window;
    window.setErrorReporter([](const QString& title, const QString& message) {
        fail((title + ": " + message).toStdString());
    });
    window.resize(1280, 800);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window)) fail("the window did not show");
    Tour tour(window, out);
    app::SceneDocument& doc = window.document();

    // 1. The sample scene, the mouse over the plume: the status bar reads both layers there.
    if (!window.openScene(samples / "ventilated-room" / "scene.json")) fail("cannot open the sample");
    tour.waitIdle();
    const std::size_t velocity = tour.layer("air velocity");
    const std::size_t temperature = tour.layer("temperature");
    tour.select<app::ShaderPanel>(ParameterGroup::Shader, velocity);
    tour.hover(0.47, 0.45);
    tour.shoot("viewer-sample");

    // 2. Another mode: the air speed as a boundary surface at 0.2 m/s.
    auto* shader = tour.select<app::ShaderPanel>(ParameterGroup::Shader, velocity);
    chooseMode(shader->modeCombo(), RenderMode::TransparentOpaqueBoundary);
    auto* surface = tour.select<app::SurfacePanel>(ParameterGroup::Surface, velocity);
    (void)surface;
    tour.hover(0.55, 0.2);
    tour.shoot("viewer-mode");

    // 3. The temperature cross-section moved towards the intake, and a second, vertical cut across it.
    chooseMode(tour.select<app::ShaderPanel>(ParameterGroup::Shader, velocity)->modeCombo(), RenderMode::Maximum);
    auto* cuts = tour.select<app::CutsPanel>(ParameterGroup::Cuts, temperature);
    cuts->positionSlider(1)->spinBox()->setValue(2.9);
    tour.hover(0.3, 0.55);
    tour.shoot("viewer-cross-section");

    // 4. The air speed only where the air is warmer than 22.5 degrees: the plume over the person.
    auto* condition = tour.select<app::ConditionPanel>(ParameterGroup::Condition, velocity);
    condition->addButton()->click();
    condition->minSlider(0)->spinBox()->setValue(22.5);
    doc.editLayer(temperature, "hide", [](VolumeLayer& v) { v.visible = false; });
    tour.hover(0.45, 0.4);
    tour.shoot("viewer-condition");
    doc.undoStack()->undo();  // the temperature layer back
    doc.editLayer(velocity, "no condition", [](VolumeLayer& v) { v.conditions.clear(); });

    // 5. The model cut open: seen from the south, a clip plane takes away the front of the room.
    window.view()->viewAll();
    window.view()->viewAlongAxis(1);
    if (window.view()->currentCamera().position.y > 0.0) window.view()->viewAlongAxis(1);  // from the south
    {
        // Up a little, so floor and walls show their cut edges.
        const Camera c = window.view()->currentCamera();
        Camera raised = c;
        raised.position = c.target + glm::dvec3(0.8, -1.0, 0.55) * glm::length(c.position - c.target) * 0.45;
        doc.setCamera(raised);
    }
    auto* clipping = tour.select<app::ClippingPanel>(ParameterGroup::ModelClipping);
    clipping->addPlaneButton()->click();  // through the middle, removing the half towards the camera
    clipping->planeOrientation()->setCurrentIndex(3);
    emit clipping->planeOrientation()->activated(3);  // removes -y: the south side
    clipping->planeOffsetSlider()->spinBox()->setValue(-1.6);  // the plane at y = 1.6 m
    window.view()->setFocus();
    QKeyEvent shift(QEvent::KeyPress, Qt::Key_Shift, Qt::ShiftModifier);
    QCoreApplication::sendEvent(window.view(), &shift);  // hold Shift: the plane's outline shows
    tour.hover(0.5, 0.6);
    tour.shoot("viewer-cutaway");
    QKeyEvent shiftUp(QEvent::KeyRelease, Qt::Key_Shift, Qt::NoModifier);
    QCoreApplication::sendEvent(window.view(), &shiftUp);

    // 6. The transfer function edited: a knot added in the alpha channel over the log histogram.
    window.view()->resetView();
    doc.edit("no clip", [](Scene& s) { s.clipping.planes.clear(); });
    auto* colour = tour.select<app::ColourPanel>(ParameterGroup::Colour, velocity);
    window.tree()->collapseItem(window.tree()->itemFor(ParameterGroup::Shader, temperature));  // room for the legend
    colour->logScaleCheck()->setChecked(true);
    app::TransferFunctionEditor* editor = colour->editor();
    const QPoint press = editor->pointFor(app::TransferFunctionEditor::kAlphaChannel, 0.22, 0.05).toPoint();
    const QPoint to = editor->pointFor(app::TransferFunctionEditor::kAlphaChannel, 0.22, 0.75).toPoint();
    QTest::mousePress(editor, Qt::LeftButton, Qt::NoModifier, press);
    QMouseEvent drag(QEvent::MouseMove, QPointF(to), editor->mapToGlobal(QPointF(to)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(editor, &drag);
    QTest::mouseRelease(editor, Qt::LeftButton, Qt::NoModifier, to);
    QTest::qWait(300);
    colour->refresh();
    tour.hover(0.5, 0.3);
    tour.shoot("viewer-colour");

    // 7. The snapshot: the same view rendered at 800 x 600, whatever the window's size.
    if (!window.saveSnapshot(out / "viewer-snapshot.png", 800, 600)) fail("snapshot failed");
    std::printf("%s\n", (out / "viewer-snapshot.png").string().c_str());
    window.statusBar()->clearMessage();

    // 8. A real building: the FZK-Haus, its upper storey and roof hidden in the Model group.
    doc.reset(Scene{}, {});
    app::ImportRequest house;
    house.kind = app::ImportRequest::Kind::BuildingModel;
    house.file = fs::path(BAUVOX_SHARED_DATA_DIR) / "ifc" / "AC14-FZK-Haus.ifc";
    window.startImport(house);
    tour.waitIdle();
    auto* model = tour.select<app::ModelPanel>(ParameterGroup::Model);
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        if ((*it)->text(0).startsWith(QStringLiteral("Dachgeschoss"))) (*it)->setCheckState(0, Qt::Unchecked);
    }
    QTest::qWait(100);
    window.view()->viewAll();
    tour.shoot("viewer-model");

    // 9. Registration: the concrete specimen's georadar, placed by control points at the block's corners.
    if (!window.openScene(samples / "concrete-specimen" / "scene.json")) fail("cannot open the specimen");
    tour.waitIdle();
    tour.select<app::RegistrationPanel>(ParameterGroup::Registration, tour.layer("georadar"));
    window.tree()->collapseItem(window.tree()->itemFor(ParameterGroup::Shader, tour.layer("ultrasound")));
    tour.hover(0.5, 0.5);
    tour.shoot("viewer-registration");

    // 10. A derived layer: the temperature's distance from 22.5 degrees, typed in the Shader panel.
    if (!window.openScene(samples / "ventilated-room" / "scene.json")) fail("cannot open the sample");
    tour.waitIdle();
    window.tree()->addDerivedLayer(tour.layer("temperature"));
    auto* derived = tour.select<app::ShaderPanel>(ParameterGroup::Shader, tour.layer("temperature derived"));
    derived->expressionEdit()->setText(QStringLiteral("abs(temperature - 22.5)"));
    emit derived->expressionEdit()->editingFinished();
    tour.select<app::ShaderPanel>(ParameterGroup::Shader, tour.layer("temperature"))->visibleCheck()->setChecked(false);
    tour.select<app::ShaderPanel>(ParameterGroup::Shader, tour.layer("temperature derived"));
    tour.waitIdle();
    tour.hover(0.5, 0.5);
    tour.shoot("viewer-derived");

    doc.reset(Scene{}, {});
    std::error_code ec;
    fs::remove_all(samples, ec);
    return 0;
}
