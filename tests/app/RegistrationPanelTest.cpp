// Registration from the GUI: control points typed, loaded or picked in the view, residuals and RMS
// shown while editing, Apply placing the layer (one undo step), on the bundled samples.

#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "ViewerFixture.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/ValueProbe.hpp"
#include "viewer/panels/RegistrationPanel.hpp"

using namespace bauvox;
using app::ParameterGroup;

class RegistrationPanelTest : public test::ViewerTest {
protected:
    app::RegistrationPanel* openPanel(std::size_t layer) {
        auto* panel = qobject_cast<app::RegistrationPanel*>(select(ParameterGroup::Registration, layer));
        EXPECT_NE(panel, nullptr);
        return panel;
    }
    /// Corners of the layer's box in its own frame, each paired with itself moved by @p shift.
    std::vector<ControlPoint> shiftedCorners(std::size_t layer, const glm::dvec3& shift) {
        const auto volume = document().layerVolume(layer);
        const Box3 box = volume->localBounds();
        const glm::dmat4 toBuilding = volume->localToBuilding();
        std::vector<ControlPoint> points;
        for (int c = 0; c < 8; ++c) {
            const glm::dvec3 local{(c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y, (c & 4) ? box.max.z : box.min.z};
            points.push_back({QStringLiteral("C%1").arg(c).toStdString(), local, glm::dvec3(toBuilding * glm::dvec4(local, 1.0)) + shift});
        }
        return points;
    }
};

TEST_F(RegistrationPanelTest, ApplyingControlPointsMovesTheLayer) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    auto* panel = openPanel(velocity);
    EXPECT_FALSE(panel->applyButton()->isEnabled()) << "no points yet";
    panel->setDraft(shiftedCorners(velocity, {0.0, 0.0, -0.5}));
    EXPECT_EQ(panel->table()->rowCount(), 8);
    EXPECT_TRUE(panel->summary()->text().contains(QStringLiteral("RMS 0.00 mm"))) << panel->summary()->text().toStdString();
    EXPECT_EQ(panel->table()->item(0, 1)->text(), QStringLiteral("0.00 mm")) << "exact points: no residual";
    ASSERT_TRUE(panel->applyButton()->isEnabled());
    EXPECT_FALSE(document().scene().volumes[velocity].registration) << "nothing changes before Apply";
    panel->applyButton()->click();
    ASSERT_TRUE(document().scene().volumes[velocity].registration);
    EXPECT_EQ(document().scene().volumes[velocity].registration->points.size(), 8u);
    const glm::dmat4 placed = document().layerLocalToBuilding(velocity);
    const glm::dmat4 file = document().layerVolume(velocity)->localToBuilding();
    EXPECT_NEAR(placed[3][2] - file[3][2], -0.5, 1e-9) << "the estimate moved the volume down by 0.5 m";
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 1.0);
    document().undoStack()->undo();
    EXPECT_FALSE(document().scene().volumes[velocity].registration);
}

TEST_F(RegistrationPanelTest, AMispickedPointIsFlaggedAndTooFewPointsAreExplained) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* panel = openPanel(velocity);
    auto points = shiftedCorners(velocity, glm::dvec3(0.0));
    points[2].building.x += 0.4;  // 40 cm off
    panel->setDraft(points);
    EXPECT_TRUE(panel->table()->item(2, 2)->text().contains(QStringLiteral("suspect"))) << panel->table()->item(2, 2)->text().toStdString() << " / " << panel->table()->item(3, 2)->text().toStdString();
    EXPECT_TRUE(panel->summary()->text().contains(QStringLiteral("mis-picked"))) << panel->summary()->text().toStdString();
    panel->setDraft({points[0], points[1]});
    EXPECT_FALSE(panel->applyButton()->isEnabled());
    EXPECT_TRUE(panel->summary()->text().contains(QStringLiteral("3"))) << "says how many it needs: " << panel->summary()->text().toStdString();
}

TEST_F(RegistrationPanelTest, PointsArePickedInTheView) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* panel = openPanel(velocity);
    panel->setDraft({ControlPoint{"A", glm::dvec3(0.0), glm::dvec3(0.0)}});
    panel->table()->selectRow(0);
    const QPoint centre = view()->rect().center();
    const auto expected = view()->probeAt(centre);
    ASSERT_TRUE(expected && expected->selectedPoint());

    QPushButton* pickModel = nullptr;
    QPushButton* pickLayer = nullptr;
    for (QPushButton* b : panel->findChildren<QPushButton*>()) {
        if (b->text() == QStringLiteral("Pick on the model")) pickModel = b;
        if (b->text() == QStringLiteral("Pick on the layer")) pickLayer = b;
    }
    ASSERT_TRUE(pickModel && pickLayer);
    pickModel->click();
    EXPECT_TRUE(view()->isPicking());
    QTest::mouseClick(view(), Qt::LeftButton, Qt::NoModifier, centre);
    EXPECT_FALSE(view()->isPicking());
    const glm::dvec3 building = panel->draft().at(0).building;
    EXPECT_LT(glm::length(building - *expected->selectedPoint()), 1e-3) << "the surface the click selects";

    pickLayer->click();
    QTest::mouseClick(view(), Qt::LeftButton, Qt::NoModifier, centre);
    const auto& value = expected->layers.at(velocity);
    ASSERT_TRUE(value.layerPoint);
    const glm::dvec3 local = glm::dvec3(glm::inverse(document().layerVolume(velocity)->localToBuilding()) * glm::dvec4(*value.layerPoint, 1.0));
    EXPECT_LT(glm::length(panel->draft().at(0).local - local), 1e-3) << "where the ray enters the layer, in its own frame";
    EXPECT_TRUE(document().layerVolume(velocity)->localBounds().contains(panel->draft().at(0).local + glm::dvec3(1e-6)) ||
                document().layerVolume(velocity)->localBounds().contains(panel->draft().at(0).local - glm::dvec3(1e-6)));

    // Escape ends picking without touching the point.
    pickModel->click();
    QTest::keyClick(view(), Qt::Key_Escape);
    EXPECT_FALSE(view()->isPicking());
    EXPECT_EQ(panel->draft().at(0).building, building);
}

namespace {

/// Distance from @p point to the nearest of @p part's triangles whose plane it projects inside.
double distanceToPartSurface(const Mesh& mesh, std::size_t part, const glm::dvec3& point) {
    double nearest = std::numeric_limits<double>::infinity();
    const MeshPart& p = mesh.parts[part];
    for (std::uint32_t i = p.firstIndex; i + 2 < p.firstIndex + p.indexCount; i += 3) {
        const glm::dvec3 a(mesh.positions[mesh.indices[i]]), b(mesh.positions[mesh.indices[i + 1]]), c(mesh.positions[mesh.indices[i + 2]]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        if (glm::length(n) < 1e-12) continue;
        const glm::dvec3 u = glm::normalize(n);
        const double planeDistance = glm::dot(point - a, u);
        const glm::dvec3 q = point - planeDistance * u;
        // Barycentric coordinates of the projection, with a little slack for points on an edge.
        const double area = glm::dot(n, n);
        const double wa = glm::dot(glm::cross(c - b, q - b), n) / area;
        const double wb = glm::dot(glm::cross(a - c, q - c), n) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < -1e-3 || wb < -1e-3 || wc < -1e-3) continue;
        nearest = std::min(nearest, std::abs(planeDistance));
    }
    return nearest;
}

}  // namespace

TEST_F(RegistrationPanelTest, PickingOnTheModelThroughAPaneGivesThePointOnTheGlass) {
    // The daylit house's view shows glazing in front of walls and floors. A click on a pane selects
    // the pane, so "Pick on the model" takes the point on the glass, not the surface behind it.
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    viewImage();
    const auto mesh = document().mesh();
    ASSERT_TRUE(mesh);
    // The CPU pick of the same view, to hold the GPU's part ids against.
    app::ValueProbe cpu;
    std::vector<std::size_t> indices;
    SceneData data = document().renderData(&indices);
    data.scene.camera = view()->currentCamera();
    cpu.update(data, indices, view()->width(), view()->height());
    std::optional<QPoint> onPane;
    std::optional<app::RenderView::GpuPick> panePick;
    int compared = 0, disagreements = 0;
    for (int y = 3; y < view()->height(); y += 7) {
        for (int x = 3; x < view()->width(); x += 7) {
            const auto gpu = view()->gpuPickAt(QPoint(x, y));
            ASSERT_TRUE(gpu.has_value()) << "the complete frame answers from its part-id targets";
            const auto reference = cpu.probe(static_cast<float>(x) + 0.5f, static_cast<float>(view()->height() - y) - 0.5f);
            ++compared;
            if (gpu->part != reference.part || gpu->translucent != reference.partTranslucent) {
                ++disagreements;
                continue;
            }
            if (gpu->part) {
                ASSERT_TRUE(gpu->point && reference.partPoint);
                EXPECT_LT(glm::length(*gpu->point - *reference.partPoint), 1e-3) << x << ", " << y;
            }
            if (!onPane && gpu->translucent && reference.surfacePoint) {
                onPane = QPoint(x, y);
                panePick = gpu;
            }
        }
    }
    std::printf("[ measured ] daylit house: GPU and CPU picks differ on %d of %d pixels\n", disagreements, compared);
    EXPECT_LE(disagreements, compared / 50) << "GPU and CPU picks differ only on edges (" << compared << " compared)";
    ASSERT_TRUE(onPane) << "the daylit house's view shows glazing in front of a wall or floor";
    const std::size_t pane = *panePick->part;
    EXPECT_EQ(mesh->parts[pane].type, "IfcWindow") << mesh->parts[pane].name;
    const auto probed = view()->probeAt(*onPane);
    ASSERT_TRUE(probed && probed->part && probed->surfacePoint);
    EXPECT_EQ(*probed->part, pane) << "the probe names the part the GPU selects";

    auto* panel = openPanel(0);
    ASSERT_NE(panel, nullptr);
    panel->setDraft({ControlPoint{"A", glm::dvec3(0.0), glm::dvec3(0.0)}});
    panel->table()->selectRow(0);
    QPushButton* pickModel = nullptr;
    for (QPushButton* b : panel->findChildren<QPushButton*>()) {
        if (b->text() == QStringLiteral("Pick on the model")) pickModel = b;
    }
    ASSERT_TRUE(pickModel);
    pickModel->click();
    QTest::mouseClick(view(), Qt::LeftButton, Qt::NoModifier, *onPane);
    EXPECT_FALSE(view()->isPicking());
    const glm::dvec3 building = panel->draft().at(0).building;
    const double offPane = distanceToPartSurface(*mesh, pane, building);
    std::printf("[ measured ] picked point %.2e m from the pane's surface\n", offPane);
    EXPECT_LT(offPane, 1e-3) << "the point lies on the pane";
    EXPECT_LT(glm::length(building - *panePick->point), 1e-6) << "where the GPU's pick meets the pane";
    const glm::dvec3 eye = view()->currentCamera().position;
    EXPECT_LT(glm::length(building - eye), glm::length(*probed->surfacePoint - eye) - 1e-3) << "in front of the surface behind the glass";

    // The renderer answers only for the frame it holds: not after an export drew another image
    // into its targets, nor once the scene changed, until the view's frame is complete again.
    view()->renderImage(64, 48);
    EXPECT_FALSE(view()->gpuPickAt(*onPane).has_value()) << "an export replaced the view's frame";
    ASSERT_TRUE(view()->probeAt(*onPane).has_value());
    EXPECT_EQ(view()->probeAt(*onPane)->part, std::optional<std::size_t>(pane)) << "the CPU pick answers meanwhile";
    viewImage();
    ASSERT_TRUE(view()->gpuPickAt(*onPane).has_value());
    EXPECT_EQ(view()->gpuPickAt(*onPane)->part, std::optional<std::size_t>(pane));
    document().edit(QStringLiteral("hide the window"), [&](Scene& scene) { scene.model->hiddenParts.push_back(mesh->parts[pane].id); });
    EXPECT_FALSE(view()->gpuPickAt(*onPane).has_value()) << "the scene changed since the frame was drawn";
    viewImage();
    ASSERT_TRUE(view()->gpuPickAt(*onPane).has_value());
    EXPECT_NE(view()->gpuPickAt(*onPane)->part, std::optional<std::size_t>(pane)) << "what lies behind the hidden window";
}

TEST_F(RegistrationPanelTest, TheSpecimensControlPointsLoadWithTheirResiduals) {
    // The concrete-specimen sample places its georadar by control points at the block's corners.
    ASSERT_TRUE(window_->openScene(samples_->path() / "concrete-specimen" / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    const std::size_t gpr = layerIndex("georadar");
    ASSERT_TRUE(document().scene().volumes[gpr].registration);
    auto* panel = openPanel(gpr);
    EXPECT_EQ(panel->table()->rowCount(), static_cast<int>(document().scene().volumes[gpr].registration->points.size()));
    EXPECT_TRUE(panel->summary()->text().contains(QStringLiteral("Applied"))) << panel->summary()->text().toStdString();
    EXPECT_TRUE(panel->summary()->text().contains(QStringLiteral("RMS")));
    // The same points from the sample's CSV file: the draft equals what is applied.
    panel->loadPoints(QString::fromStdString((samples_->path() / "concrete-specimen" / "gpr_control_points.csv").string()));
    EXPECT_EQ(panel->draft(), document().scene().volumes[gpr].registration->points);
    EXPECT_FALSE(panel->applyButton()->isEnabled()) << "nothing new to apply";
    expectViewMatchesReference();
}
