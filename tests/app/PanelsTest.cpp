// The parameter-group panels driven through their widgets: each test changes one thing the way a
// user would and checks that the scene model changed, that the view changed, and that the view
// still shows what the CPU reference renderer draws for the new scene.

#include <optional>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QTreeWidgetItemIterator>
#include <QTreeWidget>

#include <glm/trigonometric.hpp>

#include "ViewerFixture.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "viewer/TimeBar.hpp"
#include "viewer/panels/ClippingPanel.hpp"
#include "viewer/panels/ColourPanel.hpp"
#include "viewer/panels/GlobalPanels.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/panels/ModePanels.hpp"
#include "viewer/panels/ModelPanel.hpp"
#include "viewer/widgets/ColourButton.hpp"
#include "viewer/widgets/ContourEditor.hpp"
#include "viewer/widgets/NumberSlider.hpp"
#include "viewer/widgets/SurfaceEditor.hpp"
#include "viewer/widgets/TransferFunctionEditor.hpp"

using namespace bauvox;
using app::ParameterGroup;

namespace {

/// Picks the entry of @p combo whose item data is @p mode, as choosing it in the list does.
void chooseMode(QComboBox* combo, RenderMode mode) {
    for (int i = 0; i < combo->count(); ++i) {
        if (combo->itemData(i, Qt::UserRole).toInt() == static_cast<int>(mode)) {
            combo->setCurrentIndex(i);
            return;
        }
    }
    ADD_FAILURE() << "mode not in the list";
}

/// Types @p value into a number slider's box, as a user does (Enter commits it).
void typeValue(app::NumberSlider* slider, double value) { slider->spinBox()->setValue(value); }

}  // namespace

class PanelsTest : public test::ViewerTest {};

TEST_F(PanelsTest, TheOpenedSampleLooksLikeTheReferenceRender) {
    openSample();
    const Image shown = expectViewMatchesReference();
    EXPECT_GT(test::distinctColours(shown), 500u) << "not blank, not uniform";
}

TEST_F(PanelsTest, TheFullQualityFrameIsDrawnInBandsWithEventsServedBetween) {
    openSample();
    app::RenderView* v = view();
    v->setBandTargetMs(1.0);  // any real frame takes several bands
    viewImage();              // one complete frame measured: the band count follows from it
    document().edit(QStringLiteral("background"), [](Scene& s) { s.render.background = glm::dvec3(0.25, 0.3, 0.35); });
    const int before = v->frameCount();
    // A zero-interval timer runs whenever the event loop does: it must see the frame unfinished.
    bool sawUnfinished = false;
    QTimer watcher;
    QObject::connect(&watcher, &QTimer::timeout, [&] {
        if (v->frameCount() > before && !v->lastFrameFullQuality()) sawUnfinished = true;
    });
    watcher.start(0);
    ASSERT_TRUE(QTest::qWaitFor([&] { return v->frameCount() > before && v->lastFrameFullQuality(); }, 60000));
    watcher.stop();
    EXPECT_GT(v->bandCount(), 1);
    EXPECT_GE(v->frameCount() - before, v->bandCount()) << "one paint per band";
    EXPECT_TRUE(sawUnfinished) << "the event loop ran between bands";

    // Showing the finished frame again renders nothing, and it equals the frame drawn at once.
    const int painted = v->frameCount();
    const double frameMs = v->lastFrameMs();
    const Image progressive = test::toImage(v->grabCompleteFrame());
    EXPECT_EQ(v->frameCount(), painted + 1);
    EXPECT_EQ(v->lastFrameMs(), frameMs) << "no new rendering time: nothing was rendered";
    EXPECT_TRUE(v->lastFrameFullQuality());
    v->setProgressive(false);
    const Image whole = viewImage();
    EXPECT_EQ(v->bandCount(), 1);
    EXPECT_EQ(progressive.rgba, whole.rgba);
    expectViewMatchesReference();
}

TEST_F(PanelsTest, SwitchingAModeChangesSceneAndView) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    ASSERT_NE(shader, nullptr);
    chooseMode(shader->modeCombo(), RenderMode::Boundary);
    EXPECT_EQ(document().scene().volumes[velocity].mode, RenderMode::Boundary);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 2.0) << "the boundary surface replaces the maximum projection";

    // Every mode is offered and each one renders as the reference does.
    for (RenderMode mode : {RenderMode::Accumulation, RenderMode::TransparentBoundary, RenderMode::Cloud,
                            RenderMode::TransparentOpaqueBoundary}) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        chooseMode(shader->modeCombo(), mode);
        EXPECT_EQ(document().scene().volumes[velocity].mode, mode);
        expectViewMatchesReference();
    }
}

TEST_F(PanelsTest, TheShaderPanelsFormHasNoHeightForWidthRows) {
    // Qt 6.4's QFormLayout::heightForWidth writes past its row array when rows are hidden
    // (docs/design.md, "A Qt 6.4 heap overflow"): a form that hides rows must not ask it.
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    ASSERT_NE(shader, nullptr);
    const auto forms = shader->findChildren<QFormLayout*>();
    ASSERT_FALSE(forms.isEmpty());
    for (QFormLayout* form : forms) {
        for (int i = 0; i < form->count(); ++i) {
            QLayoutItem* item = form->itemAt(i);
            ASSERT_NE(item, nullptr);
            const QWidget* widget = item->widget();
            EXPECT_FALSE(item->hasHeightForWidth()) << "row item " << i << (widget ? std::string(" (") + widget->metaObject()->className() + ")" : std::string());
        }
    }
}

TEST_F(PanelsTest, TheOperatorComboCombinesALayerWithTheLayersBelowIt) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const std::size_t temperature = layerIndex("temperature");
    ASSERT_LT(velocity, temperature) << "the temperature lies below the air velocity";
    auto* below = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, temperature));
    ASSERT_NE(below, nullptr);
    EXPECT_FALSE(below->rgbaOperatorCombo()->isEnabled()) << "a cross-section ends rays: nothing to combine";
    chooseMode(below->modeCombo(), RenderMode::Cloud);
    EXPECT_TRUE(below->rgbaOperatorCombo()->isEnabled());
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    ASSERT_NE(shader, nullptr);
    EXPECT_EQ(shader->rgbaOperatorCombo()->currentData().toInt(), static_cast<int>(RgbaOperator::Merge));
    const Image merged = viewImage();
    shader->rgbaOperatorCombo()->setCurrentIndex(shader->rgbaOperatorCombo()->findData(static_cast<int>(RgbaOperator::In)));
    EXPECT_EQ(document().scene().volumes[velocity].rgbaOperator, RgbaOperator::In);
    const Image in = expectViewMatchesReference();
    EXPECT_GT(changeBetween(merged, in), 1.0) << "the air velocity only where the temperature cloud is, and the cloud gone";
}

TEST_F(PanelsTest, HidingALayerByItsTreeCheckBoxRemovesItFromTheView) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    QTreeWidgetItem* item = window_->tree()->itemFor(ParameterGroup::Shader, velocity);
    ASSERT_NE(item, nullptr);
    item->setCheckState(0, Qt::Unchecked);
    EXPECT_FALSE(document().scene().volumes[velocity].visible);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, TheValueRangeSlidersRemapTheColours) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    typeValue(shader->rangeMaxSlider(), 0.4);
    ASSERT_TRUE(document().scene().volumes[velocity].valueRange);
    EXPECT_DOUBLE_EQ((*document().scene().volumes[velocity].valueRange)[1], 0.4);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, TheBoundaryThresholdMovesTheSurface) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    chooseMode(shader->modeCombo(), RenderMode::Boundary);
    const Image before = viewImage();
    auto* surface = qobject_cast<app::SurfacePanel*>(select(ParameterGroup::Surface, velocity));
    ASSERT_NE(surface, nullptr);
    ASSERT_TRUE(surface->surfaceEditor()->isVisibleTo(surface));
    typeValue(surface->surfaceEditor()->thresholdSlider(), 0.45);
    ASSERT_TRUE(document().scene().volumes[velocity].surface.threshold);
    EXPECT_DOUBLE_EQ(*document().scene().volumes[velocity].surface.threshold, 0.45);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 0.5) << "a higher threshold shrinks the jet's surface";
}

TEST_F(PanelsTest, MovingACrossSectionMovesTheCut) {
    openSample();
    const std::size_t temperature = layerIndex("temperature");
    ASSERT_EQ(document().scene().volumes[temperature].mode, RenderMode::CrossSection);
    const Image before = viewImage();
    auto* cuts = qobject_cast<app::CutsPanel*>(select(ParameterGroup::Cuts, temperature));
    ASSERT_NE(cuts, nullptr);
    EXPECT_TRUE(cuts->enabledCheck(1)->isChecked()) << "the sample cuts along y";
    typeValue(cuts->positionSlider(1), 1.2);
    ASSERT_TRUE(document().scene().volumes[temperature].cuts[1].position);
    EXPECT_DOUBLE_EQ(*document().scene().volumes[temperature].cuts[1].position, 1.2);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
    // A second plane, switched on by its box.
    cuts->enabledCheck(0)->setChecked(true);
    EXPECT_TRUE(document().scene().volumes[temperature].cuts[0].enabled);
    expectViewMatchesReference();
}

TEST_F(PanelsTest, ContoursOnTheCrossSection) {
    openSample();
    const std::size_t temperature = layerIndex("temperature");
    ASSERT_FALSE(document().scene().volumes[temperature].contours);
    const Image before = viewImage();
    auto* cuts = qobject_cast<app::CutsPanel*>(select(ParameterGroup::Cuts, temperature));
    ASSERT_NE(cuts, nullptr);
    app::ContourEditor* editor = cuts->contourEditor();
    ASSERT_TRUE(editor->isVisible()) << "a cross-section layer has contours to set";
    const int undoBefore = document().undoStack()->count();
    editor->setChecked(true);
    ASSERT_TRUE(document().scene().volumes[temperature].contours) << "turning them on sets the scene's contours";
    EXPECT_EQ(document().undoStack()->count(), undoBefore + 1) << "one undo step";
    const ContourSettings on = *document().scene().volumes[temperature].contours;
    EXPECT_TRUE(on.layer.empty()) << "this layer's own values by default";
    EXPECT_EQ(on.step, app::ContourEditor::defaultStep(document().layerValueRange(temperature)));
    const Image lined = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, lined), 0.2) << "the lines show on the cut";
    const double step = on.step == 0.25 ? 0.5 : 0.25;
    editor->stepBox()->setValue(step);
    EXPECT_DOUBLE_EQ(document().scene().volumes[temperature].contours->step, step);
    EXPECT_EQ(document().undoStack()->count(), undoBefore + 2);
    editor->widthBox()->setValue(3.0);
    EXPECT_DOUBLE_EQ(document().scene().volumes[temperature].contours->widthPx, 3.0);
    const Image wider = expectViewMatchesReference();
    EXPECT_GT(changeBetween(lined, wider), 0.1);
    // A half-transparent red from the colour dialog (it edits alpha for contours): kept whole.
    ASSERT_TRUE(editor->colourButton()->alphaEditable());
    emit editor->colourButton()->colourPicked(QColor::fromRgbF(1.0f, 0.0f, 0.0f, 0.5f));
    const auto colour = document().scene().volumes[temperature].contours->colour;
    EXPECT_DOUBLE_EQ(colour.r, 1.0);
    EXPECT_DOUBLE_EQ(colour.g, 0.0);
    EXPECT_NEAR(colour.a, 0.5, 1e-4);  // QColor keeps 16 bits a channel
    EXPECT_EQ(document().undoStack()->count(), undoBefore + 4);
    const Image translucent = expectViewMatchesReference();
    EXPECT_GT(changeBetween(wider, translucent), 0.05);
    // Undo, step by step, back to no contours.
    for (int i = 0; i < 4; ++i) document().undoStack()->undo();
    EXPECT_FALSE(document().scene().volumes[temperature].contours);
    EXPECT_FALSE(editor->isChecked());
}

TEST_F(PanelsTest, AConditionGatesOneLayerByAnothersRange) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* condition = qobject_cast<app::ConditionPanel*>(select(ParameterGroup::Condition, velocity));
    ASSERT_NE(condition, nullptr);
    ASSERT_TRUE(condition->addButton()->isEnabled());
    condition->addButton()->click();
    ASSERT_EQ(document().scene().volumes[velocity].conditions.size(), 1u);
    EXPECT_EQ(document().scene().volumes[velocity].conditions[0].layer, "temperature");
    // Adding starts with the other layer's whole range: nothing changes yet.
    EXPECT_LT(changeBetween(before, viewImage()), 0.05);
    // Only where the air is warmer than 23 degrees: the plume over the person, not the cool jet.
    typeValue(condition->minSlider(0), 23.0);
    EXPECT_DOUBLE_EQ(document().scene().volumes[velocity].conditions[0].min, 23.0);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, AClipPlaneCutsTheModelOpen) {
    openSample();
    const Image before = viewImage();
    auto* clipping = qobject_cast<app::ClippingPanel*>(select(ParameterGroup::ModelClipping));
    ASSERT_NE(clipping, nullptr);
    clipping->addPlaneButton()->click();
    ASSERT_EQ(document().scene().clipping.planes.size(), 1u);
    EXPECT_TRUE(document().scene().clipping.planes[0].clipsModel);
    // Remove everything above 2 m: the ceiling goes, the floor stays.
    clipping->planeOrientation()->setCurrentIndex(4);
    clipping->planeOrientation()->activated(4);
    EXPECT_NEAR(document().scene().clipping.planes[0].normal.z, 1.0, 1e-9);
    typeValue(clipping->planeOffsetSlider(), 2.0);
    EXPECT_NEAR(glm::dot(document().scene().clipping.planes[0].point, glm::dvec3(0, 0, 1)), 2.0, 1e-9);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, ShiftKeysAlignTheClipPlaneAndPressingTwiceFlipsIt) {
    openSample();
    view()->setFocus();
    QTest::keyClick(view(), Qt::Key_Z, Qt::ShiftModifier);
    ASSERT_EQ(document().scene().clipping.planes.size(), 1u) << "the first Shift key makes a plane";
    EXPECT_NEAR(document().scene().clipping.planes[0].normal.z, 1.0, 1e-9);
    QTest::keyClick(view(), Qt::Key_Z, Qt::ShiftModifier);
    EXPECT_NEAR(document().scene().clipping.planes[0].normal.z, -1.0, 1e-9) << "twice: the other side";
    expectViewMatchesReference();
}

TEST_F(PanelsTest, ShiftDragTurnsTheClipPlane) {
    openSample();
    view()->setFocus();
    QTest::keyClick(view(), Qt::Key_X, Qt::ShiftModifier);
    const glm::dvec3 before = document().scene().clipping.planes.at(0).normal;
    const QPoint c = view()->rect().center();
    QTest::mousePress(view(), Qt::LeftButton, Qt::ShiftModifier, c);
    QMouseEvent move(QEvent::MouseMove, QPointF(c + QPoint(40, 0)), view()->mapToGlobal(QPointF(c + QPoint(40, 0))), Qt::NoButton,
                     Qt::LeftButton, Qt::ShiftModifier);
    QCoreApplication::sendEvent(view(), &move);
    QTest::mouseRelease(view(), Qt::LeftButton, Qt::ShiftModifier, c + QPoint(40, 0));
    const glm::dvec3 after = document().scene().clipping.planes.at(0).normal;
    EXPECT_LT(glm::dot(before, after), 0.99) << "the normal turned";
    EXPECT_NEAR(glm::length(after), 1.0, 1e-9);
    expectViewMatchesReference();
}

TEST_F(PanelsTest, HidingAPartOfTheModelInTheTree) {
    openSample();
    const Image before = viewImage();
    auto* model = qobject_cast<app::ModelPanel*>(select(ParameterGroup::Model));
    ASSERT_NE(model, nullptr);
    QTreeWidgetItem* wall = nullptr;
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        if ((*it)->text(0).startsWith(QStringLiteral("Wall-East"))) wall = *it;
    }
    ASSERT_NE(wall, nullptr);
    wall->setCheckState(0, Qt::Unchecked);
    ASSERT_TRUE(QTest::qWaitFor([&] { return document().scene().model && !document().scene().model->hiddenParts.empty(); }, 2000));
    ASSERT_EQ(document().scene().model->hiddenParts.size(), 1u);
    const auto& parts = document().mesh()->parts;
    const auto east = std::find_if(parts.begin(), parts.end(), [](const MeshPart& p) { return p.name == "Wall-East"; });
    ASSERT_NE(east, parts.end());
    EXPECT_EQ(document().scene().model->hiddenParts[0], east->id);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0) << "the east wall is gone: the view sees through";
}

TEST_F(PanelsTest, IsolatingFramingAndDescribingAModelPart) {
    openSample();
    auto* model = qobject_cast<app::ModelPanel*>(select(ParameterGroup::Model));
    ASSERT_NE(model, nullptr);
    const auto& parts = document().mesh()->parts;
    const auto east = static_cast<std::size_t>(
        std::find_if(parts.begin(), parts.end(), [](const MeshPart& p) { return p.name == "Wall-East"; }) - parts.begin());
    ASSERT_LT(east, parts.size());
    // Selecting the part in the tree shows what the model says about it.
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        if ((*it)->text(0).startsWith(QStringLiteral("Wall-East"))) model->tree()->setCurrentItem(*it);
    }
    EXPECT_TRUE(model->details()->text().contains(QStringLiteral("Name: Wall-East"))) << model->details()->text().toStdString();
    // Frame: the camera now looks at the wall, from the direction it looked before.
    const Camera before = view()->currentCamera();
    ASSERT_TRUE(model->frameParts({east}));
    ASSERT_TRUE(document().scene().camera.has_value());
    const Box3 wall = document().mesh()->partBounds(east);
    EXPECT_LT(glm::length(document().scene().camera->target - wall.center()), 1e-6);
    EXPECT_GT(glm::dot(glm::normalize(before.target - before.position),
                       glm::normalize(document().scene().camera->target - document().scene().camera->position)),
              0.999);
    // Isolate: every other part is hidden, the wall stays, and one undo brings them back.
    model->isolate({east});
    ASSERT_TRUE(document().scene().model.has_value());
    for (std::size_t i = 0; i < parts.size(); ++i) {
        bool hidden = false;
        for (const std::string& pattern : document().scene().model->hiddenParts) hidden = hidden || partMatches(parts[i], pattern);
        EXPECT_EQ(hidden, i != east) << parts[i].name;
    }
    document().undoStack()->undo();
    EXPECT_TRUE(document().scene().model->hiddenParts.empty());
    EXPECT_FALSE(model->showLayersOnlyInRoom(east)) << "a wall is not a room";
}

TEST_F(PanelsTest, ClickingTheModelInTheViewSelectsThePartAndADoubleClickFramesIt) {
    openSample();
    select(ParameterGroup::Light);  // any other panel: the click must bring up the Model panel
    viewImage();
    const auto mesh = document().mesh();
    // Pixels over a model part (a wall, not a layer's cut in front of it) and over none.
    std::optional<QPoint> onPart, offPart;
    std::optional<std::size_t> expected;
    for (int y = 4; y < view()->height() && !(onPart && offPart); y += 12) {
        for (int x = 4; x < view()->width() && !(onPart && offPart); x += 12) {
            const auto r = view()->probeAt(QPoint(x, y));
            ASSERT_TRUE(r.has_value());
            if (r->part && !onPart) {
                onPart = QPoint(x, y);
                expected = r->part;
                // The probe's part point lies on the part it names.
                const Box3 bounds = mesh->partBounds(*r->part);
                ASSERT_TRUE(r->partPoint.has_value());
                for (int k = 0; k < 3; ++k) {
                    EXPECT_GE((*r->partPoint)[k], bounds.min[k] - 1e-3) << mesh->parts[*r->part].name;
                    EXPECT_LE((*r->partPoint)[k], bounds.max[k] + 1e-3) << mesh->parts[*r->part].name;
                }
            }
            if (!r->part && !offPart) offPart = QPoint(x, y);
        }
    }
    ASSERT_TRUE(onPart && offPart) << "the sample's view shows model parts and something else";
    QTest::mouseClick(view(), Qt::LeftButton, {}, *onPart);
    QCoreApplication::processEvents();
    auto* model = qobject_cast<app::ModelPanel*>(window_->panels()->currentPanel());
    ASSERT_NE(model, nullptr) << "the click shows the Model panel";
    ASSERT_NE(model->tree()->currentItem(), nullptr);
    EXPECT_EQ(model->tree()->currentItem()->data(0, Qt::UserRole + 1).toInt(), static_cast<int>(*expected));
    const MeshPart& part = mesh->parts[*expected];
    EXPECT_TRUE(model->details()->text().contains(QString::fromStdString("Name: " + part.name))) << model->details()->text().toStdString();
    // A click beside the model clears the selection and keeps the panel.
    QTest::mouseClick(view(), Qt::LeftButton, {}, *offPart);
    QCoreApplication::processEvents();
    EXPECT_EQ(window_->panels()->currentPanel(), model);
    EXPECT_EQ(model->tree()->currentItem(), nullptr);
    EXPECT_TRUE(model->details()->text().isEmpty());
    // A double click frames the part: the camera looks at its centre.
    QTest::mouseDClick(view(), Qt::LeftButton, {}, *onPart);
    QCoreApplication::processEvents();
    ASSERT_TRUE(document().scene().camera.has_value());
    EXPECT_LT(glm::length(document().scene().camera->target - mesh->partBounds(*expected).center()), 1e-6);
}

TEST_F(PanelsTest, ClickingAGlazedWindowSelectsItAndTheProbeStillReadsTheDataBehindIt) {
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    select(ParameterGroup::Light);
    viewImage();
    const auto mesh = document().mesh();
    ASSERT_TRUE(mesh);
    // A pixel whose nearest surface is a translucent pane of the IFC model's glazing, with an
    // opaque surface (a wall, a floor) behind it.
    std::optional<QPoint> onPane;
    std::optional<app::ValueProbe::Result> paneProbe;
    for (int y = 2; y < view()->height() && !onPane; y += 6) {
        for (int x = 2; x < view()->width() && !onPane; x += 6) {
            auto r = view()->probeAt(QPoint(x, y));
            ASSERT_TRUE(r.has_value());
            if (r->part && r->partTranslucent && r->surfacePoint) {
                onPane = QPoint(x, y);
                paneProbe = std::move(r);
            }
        }
    }
    ASSERT_TRUE(onPane) << "the daylit house's view shows glazing in front of a wall or floor";
    const std::size_t paneIndex = *paneProbe->part;
    const MeshPart& pane = mesh->parts[paneIndex];
    EXPECT_EQ(pane.type, "IfcWindow") << pane.name;
    ASSERT_TRUE(paneProbe->partPoint.has_value());
    const Box3 bounds = mesh->partBounds(paneIndex);
    for (int k = 0; k < 3; ++k) {
        EXPECT_GE((*paneProbe->partPoint)[k], bounds.min[k] - 1e-3) << pane.name;
        EXPECT_LE((*paneProbe->partPoint)[k], bounds.max[k] + 1e-3) << pane.name;
    }
    // The values are those of the ray through the pane: it ends behind the glass, not on it.
    const glm::dvec3 eye = view()->currentCamera().position;
    EXPECT_GT(glm::length(*paneProbe->surfacePoint - eye), glm::length(*paneProbe->partPoint - eye) + 1e-3);
    EXPECT_FALSE(paneProbe->layers.empty());
    // A click on the pane selects the window in the tree and shows what it is.
    QTest::mouseClick(view(), Qt::LeftButton, {}, *onPane);
    QCoreApplication::processEvents();
    auto* model = qobject_cast<app::ModelPanel*>(window_->panels()->currentPanel());
    ASSERT_NE(model, nullptr) << "the click shows the Model panel";
    ASSERT_NE(model->tree()->currentItem(), nullptr);
    EXPECT_EQ(model->tree()->currentItem()->data(0, Qt::UserRole + 1).toInt(), static_cast<int>(paneIndex));
    const QString details = model->details()->text();
    EXPECT_TRUE(details.contains(QString::fromStdString(pane.id))) << details.toStdString();
    EXPECT_TRUE(details.contains(QStringLiteral("IfcWindow"))) << details.toStdString();
    // Hidden, the window no longer takes the click: what lay behind it does.
    document().edit(QStringLiteral("hide the window"), [&](Scene& s) { s.model->hiddenParts.push_back(pane.id); });
    QCoreApplication::processEvents();
    const auto behind = view()->probeAt(*onPane);
    ASSERT_TRUE(behind.has_value());
    EXPECT_NE(behind->part, std::optional<std::size_t>(paneIndex));
}

TEST_F(PanelsTest, TheModelTreeIsTheIfcSpatialStructureAndEachLevelHidesWhatIsUnderIt) {
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    const auto mesh = document().mesh();
    ASSERT_TRUE(mesh);
    auto* model = qobject_cast<app::ModelPanel*>(select(ParameterGroup::Model));
    ASSERT_NE(model, nullptr);
    ASSERT_EQ(model->grouping()->currentIndex(), 0) << "the spatial tree is the default";
    // The path from the top to each element: project > site > building > storey > class > element.
    const auto pathTo = [](QTreeWidgetItem* item) {
        QStringList path;
        for (QTreeWidgetItem* up = item->parent(); up; up = up->parent()) path.prepend(up->text(0).section(QStringLiteral("  ["), 0, 0));
        return path;
    };
    std::size_t elements = 0;
    QTreeWidgetItem* groundFloor = nullptr;
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        const int index = (*it)->data(0, Qt::UserRole + 1).toInt();
        if (index < 0) {
            if ((*it)->text(0).startsWith(QStringLiteral("Ground floor"))) groundFloor = *it;
            continue;
        }
        const MeshPart& part = mesh->parts[static_cast<std::size_t>(index)];
        if (part.isRoom()) continue;
        ++elements;
        const QStringList expected{QStringLiteral("Daylit house"), QStringLiteral("Site"), QStringLiteral("Daylit house"),
                                   QString::fromStdString(part.storey), QString::fromStdString(part.type)};
        EXPECT_EQ(pathTo(*it), expected) << part.name;
    }
    EXPECT_EQ(elements, static_cast<std::size_t>(std::count_if(mesh->parts.begin(), mesh->parts.end(), [](const MeshPart& p) { return !p.isRoom(); })));
    // Opened down to the storeys, not further.
    ASSERT_NE(groundFloor, nullptr);
    EXPECT_TRUE(groundFloor->parent()->isExpanded());
    EXPECT_FALSE(groundFloor->isExpanded());
    // Unchecking the storey hides every element in it, and only those.
    groundFloor->setCheckState(0, Qt::Unchecked);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !document().scene().model->hiddenParts.empty(); }, 2000));
    for (const MeshPart& part : mesh->parts) {
        if (part.isRoom()) continue;
        bool hidden = false;
        for (const std::string& pattern : document().scene().model->hiddenParts) hidden = hidden || partMatches(part, pattern);
        EXPECT_EQ(hidden, part.storey == "Ground floor") << part.name;
    }
    document().undoStack()->undo();
    EXPECT_TRUE(document().scene().model->hiddenParts.empty());
    // By class: one level of classes above the elements.
    model->grouping()->setCurrentIndex(1);
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        const int index = (*it)->data(0, Qt::UserRole + 1).toInt();
        if (index < 0 || mesh->parts[static_cast<std::size_t>(index)].isRoom()) continue;
        EXPECT_EQ(pathTo(*it), QStringList{QString::fromStdString(mesh->parts[static_cast<std::size_t>(index)].type)});
    }
}

TEST_F(PanelsTest, XRayingTheWallsOfTheIfcHouseShowsTheDaylightBehindThem) {
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    const auto mesh = document().mesh();
    ASSERT_TRUE(mesh);
    auto* model = qobject_cast<app::ModelPanel*>(select(ParameterGroup::Model));
    ASSERT_NE(model, nullptr);
    std::vector<std::size_t> walls;
    std::string wallClass;
    for (std::size_t i = 0; i < mesh->parts.size(); ++i) {
        if (mesh->parts[i].type.starts_with("IfcWall")) {
            walls.push_back(i);
            wallClass = mesh->parts[i].type;
        }
    }
    ASSERT_FALSE(walls.empty());
    const Image before = viewImage();
    model->setXray(walls, true);
    ASSERT_TRUE(document().scene().model.has_value());
    EXPECT_EQ(document().scene().model->xrayParts, std::vector<std::string>{wallClass}) << "the whole class, by its name";
    for (std::size_t i = 0; i < mesh->parts.size(); ++i) EXPECT_EQ(model->isXrayed(i), mesh->parts[i].type == wallClass) << mesh->parts[i].name;
    // Drawn see-through, as the reference draws it, and marked in the tree.
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0) << "the walls are see-through";
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        const int index = (*it)->data(0, Qt::UserRole + 1).toInt();
        if (index < 0) continue;
        EXPECT_EQ((*it)->font(0).italic(), mesh->parts[static_cast<std::size_t>(index)].type == wallClass);
    }
    // One wall solid again: the others stay x-rayed, by their ids now.
    model->setXray({walls[0]}, false);
    EXPECT_FALSE(model->isXrayed(walls[0]));
    for (std::size_t k = 1; k < walls.size(); ++k) EXPECT_TRUE(model->isXrayed(walls[k]));
    document().undoStack()->undo();
    document().undoStack()->undo();
    EXPECT_TRUE(document().scene().model->xrayParts.empty());
}

TEST_F(PanelsTest, ShowingLayersOnlyInARoomOfTheIfcHouse) {
    // The daylit house's IFC4 model has rooms (IfcSpace): listed without a check box, and the
    // clip box they set keeps every layer inside the room while the model stays whole.
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    ASSERT_TRUE(document().mesh());
    auto* model = qobject_cast<app::ModelPanel*>(select(ParameterGroup::Model));
    ASSERT_NE(model, nullptr);
    const auto& parts = document().mesh()->parts;
    const auto kitchen = static_cast<std::size_t>(
        std::find_if(parts.begin(), parts.end(), [](const MeshPart& p) { return p.longName == "Kitchen"; }) - parts.begin());
    ASSERT_LT(kitchen, parts.size());
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        if ((*it)->data(0, Qt::UserRole + 1).toInt() == static_cast<int>(kitchen)) {
            EXPECT_FALSE((*it)->flags() & Qt::ItemIsUserCheckable) << "a room has no check box: it is never drawn";
            ASSERT_NE((*it)->parent(), nullptr);
            EXPECT_TRUE((*it)->parent()->text(0).startsWith(QStringLiteral("Rooms"))) << "rooms are listed on their own";
        }
    }
    // Every group outside "Rooms" keeps its check box (a room among a storey's parts would leave
    // the storey, and every level above it, without one).
    for (QTreeWidgetItemIterator it(model->tree()); *it; ++it) {
        QTreeWidgetItem* top = *it;
        while (top->parent()) top = top->parent();
        if (top->text(0).startsWith(QStringLiteral("Rooms"))) continue;
        EXPECT_TRUE((*it)->data(0, Qt::CheckStateRole).isValid()) << (*it)->text(0).toStdString();
    }
    const Image before = viewImage();
    ASSERT_TRUE(model->showLayersOnlyInRoom(kitchen));
    ASSERT_TRUE(document().scene().clipping.box.has_value());
    const ClipBox& box = *document().scene().clipping.box;
    const Box3 room = document().mesh()->partBounds(kitchen);
    EXPECT_EQ(box.min, room.min);
    EXPECT_EQ(box.max, room.max);
    EXPECT_FALSE(box.removeInside);
    EXPECT_FALSE(box.clipsModel);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0) << "the living room's daylight is gone";
}

TEST_F(PanelsTest, ADerivedLayerIsEvaluatedFromItsOperandsAndDrawn) {
    // scene-derived.json: the air speed masked by the temperature, a layer without a file.
    ASSERT_TRUE(window_->openScene(sampleFolder() / "scene-derived.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    const auto& layers = document().scene().volumes;
    const auto derived = static_cast<std::size_t>(std::find_if(layers.begin(), layers.end(), [](const VolumeLayer& l) { return l.derived(); }) - layers.begin());
    ASSERT_LT(derived, layers.size());
    ASSERT_NE(document().layerVolume(derived), nullptr) << document().layerError(derived).toStdString();
    EXPECT_TRUE(document().layerError(derived).isEmpty());
    EXPECT_TRUE(document().missingVolumes().size() == 0u) << "nothing is read for a derived layer";
    const Image shown = expectViewMatchesReference();
    EXPECT_GT(test::distinctColours(shown), 200u);
    // Renaming an operand (an edit the scene file's checks would refuse) leaves the layer without
    // a volume and says why; the rest of the scene still draws.
    std::size_t operand = 0;
    while (operand < layers.size() && (layers[operand].derived() || layers[derived].expression.find(layers[operand].name) == std::string::npos)) ++operand;
    ASSERT_LT(operand, layers.size());
    const auto evaluated = document().layerVolume(derived);
    Camera moved = document().scene().camera.value_or(Camera{});
    moved.position += glm::dvec3(0.5, 0.0, 0.0);
    document().setCamera(moved);
    EXPECT_EQ(document().layerVolume(derived), evaluated) << "a camera move keeps the evaluated volume";
    document().edit(QStringLiteral("rename"), [&](Scene& s) { s.volumes[operand].name = "renamed"; });
    EXPECT_EQ(document().layerVolume(derived), nullptr);
    EXPECT_FALSE(document().layerError(derived).isEmpty());
    expectViewMatchesReference();
    document().undoStack()->undo();
    ASSERT_NE(document().layerVolume(derived), nullptr) << "undoing the rename brings the operand back";
    EXPECT_TRUE(document().layerError(derived).isEmpty());
}

TEST_F(PanelsTest, DerivedLayersAreMadeAndTheirExpressionsEditedInTheShaderPanel) {
    ASSERT_TRUE(window_->openScene(sampleFolder() / "scene-derived.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    const std::size_t temperature = layerIndex("temperature");
    window_->tree()->addDerivedLayer(temperature);
    QCoreApplication::processEvents();
    const std::size_t made = temperature + 1;
    ASSERT_EQ(document().scene().volumes.at(made).name, "temperature derived");
    EXPECT_EQ(document().scene().volumes[made].expression, "temperature");
    auto* shader = qobject_cast<app::ShaderPanel*>(window_->panels()->currentPanel());
    ASSERT_NE(shader, nullptr) << "the new layer's Shader panel is shown";
    QLineEdit* edit = shader->expressionEdit();
    EXPECT_TRUE(edit->isVisibleTo(shader));
    EXPECT_EQ(edit->text(), QStringLiteral("temperature"));
    waitUntilIdle();
    ASSERT_NE(document().layerVolume(made), nullptr) << document().layerError(made).toStdString();
    EXPECT_EQ(document().derivedGridLayer(made), std::optional<std::size_t>(temperature)) << "evaluated on its operand's grid";
    EXPECT_EQ(document().derivedGridLayer(temperature), std::nullopt) << "a file layer has its own grid";

    // An expression that names no layer of the scene says where and is not applied.
    edit->clear();
    QTest::keyClicks(edit, QStringLiteral("temperature - nope"));
    EXPECT_EQ(shader->expressionProblemLabel()->text(), QStringLiteral("at character 15: unknown layer \"nope\""));
    QTest::keyClick(edit, Qt::Key_Return);
    EXPECT_EQ(document().scene().volumes[made].expression, "temperature") << "the scene keeps the last sound expression";
    EXPECT_EQ(edit->text(), QStringLiteral("temperature - nope")) << "the text stays to be mended";

    // A sound one is applied as one undo step and evaluated.
    edit->clear();
    QTest::keyClicks(edit, QStringLiteral("2 * temperature - 20"));
    EXPECT_TRUE(shader->expressionProblemLabel()->text().isEmpty());
    QTest::keyClick(edit, Qt::Key_Return);
    ASSERT_EQ(document().scene().volumes[made].expression, "2 * temperature - 20");
    waitUntilIdle();
    const auto derived = document().layerVolume(made);
    const auto source = document().layerVolume(temperature);
    ASSERT_TRUE(derived && source) << document().layerError(made).toStdString();
    // On the operand's own grid: voxel for voxel 2 T - 20.
    ASSERT_EQ(derived->dims(), source->dims());
    for (std::uint64_t i = 0; i < 5; ++i) {
        const std::uint64_t x = i * (source->dims()[0] - 1) / 4, y = i * (source->dims()[1] - 1) / 4, z = (4 - i) * (source->dims()[2] - 1) / 4;
        EXPECT_NEAR(derived->valueAt(x, y, z), 2.0 * source->valueAt(x, y, z, document().layerTimeStep(temperature)) - 20.0, 1e-4);
    }
    expectViewMatchesReference();
    document().undoStack()->undo();
    EXPECT_EQ(document().scene().volumes[made].expression, "temperature");

    // The Insert menu lists the other layers (quoted where they need it) and the functions.
    QMenu* menu = shader->insertButton()->menu();
    ASSERT_NE(menu, nullptr);
    emit menu->aboutToShow();
    QStringList entries;
    for (QAction* a : menu->actions()) entries << a->text();
    EXPECT_TRUE(entries.contains(QStringLiteral("air velocity"))) << entries.join(", ").toStdString();
    EXPECT_TRUE(entries.contains(QStringLiteral("mask(, lo, hi)"))) << entries.join(", ").toStdString();
    EXPECT_FALSE(entries.contains(QStringLiteral("temperature derived"))) << "not the layer itself";
    edit->setText(QStringLiteral("temperature + "));
    edit->setCursorPosition(static_cast<int>(edit->text().size()));
    for (QAction* a : menu->actions()) {
        if (a->text() == QStringLiteral("air velocity")) a->trigger();
    }
    EXPECT_EQ(edit->text(), QStringLiteral("temperature + \"air velocity\""));

    // Renaming an operand rewrites every expression that reads it: the layers still evaluate.
    auto* operand = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, temperature));
    ASSERT_NE(operand, nullptr);
    operand->nameEdit()->setText(QStringLiteral("room air"));
    emit operand->nameEdit()->editingFinished();
    waitUntilIdle();
    for (std::size_t i = 0; i < document().scene().volumes.size(); ++i) {
        const VolumeLayer& l = document().scene().volumes[i];
        if (!l.derived()) continue;
        EXPECT_EQ(l.expression.find("temperature"), std::string::npos) << l.expression;
        EXPECT_TRUE(document().layerError(i).isEmpty()) << l.name << ": " << document().layerError(i).toStdString();
        EXPECT_NE(document().layerVolume(i), nullptr) << l.name;
    }
    EXPECT_EQ(document().scene().volumes[made].expression, "\"room air\"");
}

TEST_F(PanelsTest, TheLightPanelTurnsTheLight) {
    openSample();
    const Image before = viewImage();
    auto* light = qobject_cast<app::LightPanel*>(select(ParameterGroup::Light));
    ASSERT_NE(light, nullptr);
    const glm::dvec3 was = document().scene().light.direction;
    typeValue(light->azimuthSlider(), light->azimuthSlider()->value() + 120.0);
    EXPECT_LT(glm::dot(glm::normalize(was), glm::normalize(document().scene().light.direction)), 0.9);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, TheLocationPanelMovesALayer) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* location = qobject_cast<app::LocationPanel*>(select(ParameterGroup::Location, velocity));
    ASSERT_NE(location, nullptr);
    location->field(2)->setValue(-0.6);  // 0.6 m down
    EXPECT_NEAR(document().scene().volumes[velocity].transform[3][2], -0.6, 1e-9);
    location->field(5)->setValue(30.0);  // and turned 30 degrees about z
    const auto& m = document().scene().volumes[velocity].transform;
    EXPECT_NEAR(std::atan2(m[0][1], m[0][0]), glm::radians(30.0), 1e-9);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, TheMinMaxBoxCropsALayer) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* minMax = qobject_cast<app::MinMaxPanel*>(select(ParameterGroup::MinMax, velocity));
    ASSERT_NE(minMax, nullptr);
    minMax->enabledCheck()->setChecked(true);
    ASSERT_TRUE(document().scene().volumes[velocity].subset);
    EXPECT_LT(changeBetween(before, viewImage()), 0.05) << "the whole box first";
    typeValue(minMax->boundSlider(3), 2.5);  // max x: the jet's far half goes
    EXPECT_DOUBLE_EQ(document().scene().volumes[velocity].subset->max.x, 2.5);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
}

TEST_F(PanelsTest, TheStepWidthIsGlobal) {
    openSample();
    auto* rendering = qobject_cast<app::VolumeRenderingPanel*>(select(ParameterGroup::VolumeRendering));
    ASSERT_NE(rendering, nullptr);
    EXPECT_TRUE(rendering->automaticStep()->isChecked());
    rendering->automaticStep()->setChecked(false);
    typeValue(rendering->stepSlider(), 80.0);
    EXPECT_DOUBLE_EQ(document().scene().render.stepSize, 0.08);
    expectViewMatchesReference();
}

TEST_F(PanelsTest, UndoAndRedoRestoreParameterChanges) {
    openSample();
    const Scene original = document().scene();
    const std::size_t velocity = layerIndex("air velocity");
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, velocity));
    chooseMode(shader->modeCombo(), RenderMode::Cloud);
    const Scene changed = document().scene();
    EXPECT_TRUE(document().isModified());
    document().undoStack()->undo();
    EXPECT_EQ(document().scene(), original);
    EXPECT_EQ(shader->modeCombo()->currentData(Qt::UserRole).toInt(), static_cast<int>(RenderMode::Maximum)) << "the panel follows";
    document().undoStack()->redo();
    EXPECT_EQ(document().scene(), changed);
    expectViewMatchesReference();
}

TEST_F(PanelsTest, TheTimeBarPlaysStepsOffsetsAndFreezesLayers) {
    openSample();
    // A three-step series inside the room: a blob moving along x from step to step.
    test::TempDir dir;
    Volume series({24, 20, 16}, ScalarType::Float32, 3);
    for (std::size_t step = 0; step < 3; ++step) {
        const auto values = series.mutableValues<float>(step);
        for (std::uint64_t z = 0; z < 16; ++z)
            for (std::uint64_t y = 0; y < 20; ++y)
                for (std::uint64_t x = 0; x < 24; ++x) {
                    const double dx = static_cast<double>(x) - 5.0 - 6.0 * static_cast<double>(step), dy = static_cast<double>(y) - 10.0,
                                 dz = static_cast<double>(z) - 8.0;
                    values[series.linearIndex(x, y, z)] = static_cast<float>(std::exp(-(dx * dx + dy * dy + dz * dz) / 8.0));
                }
    }
    series.setName("series");
    series.setSpacing(glm::dvec3(0.1));
    series.setOrigin(glm::dvec3(1.0, 1.0, 0.5));
    series.setTimes({0.0, 60.0, 120.0});
    importVolumeAsLayer(series, dir.path() / "series.vdb", RenderMode::Maximum);
    const std::size_t layer = layerIndex("series");
    auto* shader = qobject_cast<app::ShaderPanel*>(select(ParameterGroup::Shader, layer));
    ASSERT_NE(shader, nullptr);
    app::TimeBar* bar = window_->timeBar();
    ASSERT_NE(bar, nullptr);
    EXPECT_EQ(bar->unitLabel()->text(), QStringLiteral("s")) << "the series' times are seconds";
    EXPECT_EQ(app::timeBarTicks(app::timeBarRows(document())), (std::vector<double>{0.0, 60.0, 120.0}));
    ASSERT_TRUE(bar->playButton()->isEnabled());
    EXPECT_EQ(shader->frozenStepBox()->maximum(), 2);
    const Image first = viewImage();

    // Play at 10 steps/s, in a loop: 0, 60, 120, 0, 60 s.
    bar->speedCombo()->setCurrentIndex(bar->speedCombo()->findData(10.0));
    bar->playButton()->setChecked(true);
    std::vector<std::size_t> seen{document().layerTimeStep(layer)};
    EXPECT_TRUE(QTest::qWaitFor([&] {
        const std::size_t step = document().layerTimeStep(layer);
        if (step != seen.back()) seen.push_back(step);
        return seen.size() >= 5;
    }, 10000));
    bar->playButton()->setChecked(false);
    EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2, 0, 1})) << "step by step, in a loop";
    const double stopped = document().scene().time.current;
    QTest::qWait(300);
    EXPECT_EQ(document().scene().time.current, stopped) << "stopped";
    EXPECT_EQ(bar->timeBox()->value(), stopped) << "the time box follows";
    EXPECT_GT(changeBetween(first, viewImage()), 0.1) << "the view shows the other step";
    expectViewMatchesReference();
    // The played times are one undo step.
    document().undoStack()->undo();
    EXPECT_EQ(document().scene().time.current, 0.0);
    EXPECT_EQ(document().layerTimeStep(layer), 0u);

    // Step forward and back through the ticks; without loop the end holds.
    bar->loopButton()->setChecked(false);
    bar->nextButton()->click();
    EXPECT_EQ(document().scene().time.current, 60.0);
    bar->nextButton()->click();
    bar->nextButton()->click();
    EXPECT_EQ(document().scene().time.current, 120.0) << "the end holds without loop";
    bar->previousButton()->click();
    EXPECT_EQ(document().scene().time.current, 60.0);

    // An offset of +60 s shows the next step at the same scene time; its ticks move by -60 s.
    shader->timeOffsetBox()->setValue(60.0);
    EXPECT_EQ(document().scene().volumes[layer].time.offset, 60.0);
    EXPECT_EQ(document().layerTimeStep(layer), 2u);
    EXPECT_EQ(app::timeBarTicks(app::timeBarRows(document())), (std::vector<double>{-60.0, 0.0, 60.0}));
    // Frozen: keeps the step shown now whatever the time.
    shader->frozenCheck()->setChecked(true);
    EXPECT_EQ(document().scene().volumes[layer].time.frozenStep, std::optional<std::size_t>(2));
    bar->timeBox()->setValue(0.0);
    EXPECT_EQ(document().layerTimeStep(layer), 2u) << "frozen";
    shader->frozenStepBox()->setValue(1);
    EXPECT_EQ(document().layerTimeStep(layer), 1u);
    EXPECT_NE(shader->timeLabel()->text().indexOf(QStringLiteral("frozen")), -1) << shader->timeLabel()->text().toStdString();
    shader->frozenCheck()->setChecked(false);
    EXPECT_FALSE(document().scene().volumes[layer].time.frozenStep);

    // Linear: halfway between two steps the layer blends them, and the view matches the reference.
    shader->timeOffsetBox()->setValue(0.0);
    bar->interpolationCombo()->setCurrentIndex(1);
    EXPECT_EQ(document().scene().time.interpolation, TimeInterpolation::Linear);
    bar->timeBox()->setValue(90.0);
    const auto resolved = document().resolvedLayer(layer);
    ASSERT_TRUE(resolved);
    EXPECT_EQ(resolved->timeStep, 1u);
    EXPECT_EQ(resolved->blendStep, 2u);
    EXPECT_DOUBLE_EQ(resolved->timeBlend, 0.5);
    expectViewMatchesReference();
    // The track picks times by position.
    app::TimeTrack* track = bar->track();
    QTest::mouseClick(track, Qt::LeftButton, {}, QPoint(track->xOf(120.0), track->height() / 2));
    EXPECT_NEAR(document().scene().time.current, 120.0, 120.0 / track->width() * 2.0);
}

TEST_F(PanelsTest, TheTransientRoomShowsBothLayersOnOneTimeLineTheTemperatureAMinuteBehind) {
    // The bundled transient sample: the air speed on the time line, the temperature offset by -60 s.
    ASSERT_TRUE(window_->openScene(sampleFolder() / "scene-transient.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    const std::size_t velocity = layerIndex("air velocity"), temperature = layerIndex("temperature");
    app::TimeBar* bar = window_->timeBar();
    ASSERT_NE(bar, nullptr);
    EXPECT_EQ(bar->unitLabel()->text(), QStringLiteral("s"));
    ASSERT_TRUE(bar->playButton()->isEnabled());
    EXPECT_EQ(bar->interpolationCombo()->currentIndex(), 1) << "linear, as the scene says";
    const auto expectSteps = [&](double sceneTime, std::size_t speedStep, std::size_t temperatureStep, double blend) {
        SCOPED_TRACE("scene time " + std::to_string(sceneTime));
        EXPECT_EQ(document().scene().time.current, sceneTime);
        const auto speed = document().resolvedLayer(velocity), temp = document().resolvedLayer(temperature);
        ASSERT_TRUE(speed && temp);
        EXPECT_EQ(speed->time, sceneTime);
        EXPECT_EQ(temp->time, sceneTime - 60.0) << "the offset";
        EXPECT_EQ(speed->timeStep, speedStep);
        EXPECT_EQ(temp->timeStep, temperatureStep);
        EXPECT_DOUBLE_EQ(speed->timeBlend, blend);
        EXPECT_DOUBLE_EQ(temp->timeBlend, blend);
        EXPECT_EQ(document().layerTimeStep(velocity), speedStep);
        EXPECT_EQ(document().layerTimeStep(temperature), temperatureStep);
    };
    // Opened at 60 s: the air speed's step 2 (60 s), the temperature's step 0 (0 s).
    expectSteps(60.0, 2, 0, 0.0);
    expectViewMatchesReference();

    // 210 s on the time bar: steps 7 (210 s) and 5 (150 s); the plume has grown, the room stratified.
    bar->timeBox()->setValue(210.0);
    expectSteps(210.0, 7, 5, 0.0);
    const Image later = expectViewMatchesReference();

    // Between steps both layers blend their two neighbours: 135 s is halfway from 4 to 5, and
    // 75 s halfway from 2 to 3.
    bar->timeBox()->setValue(135.0);
    expectSteps(135.0, 4, 2, 0.5);
    expectViewMatchesReference();

    // Back at 60 s (the window's layout settled since the first frame, so the sizes agree): the
    // younger plume and the unstratified room look different from 210 s.
    bar->timeBox()->setValue(60.0);
    expectSteps(60.0, 2, 0, 0.0);
    const Image start = viewImage();
    ASSERT_EQ(start.height, later.height);
    EXPECT_GT(changeBetween(start, later), 0.1) << "the view shows the later steps";
}

