// Registration from the GUI: control points typed, loaded or picked in the view, residuals and RMS
// shown while editing, Apply placing the layer (one undo step), on the bundled samples.

#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>

#include <glm/matrix.hpp>

#include "ViewerFixture.hpp"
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
    ASSERT_TRUE(expected && expected->surfacePoint);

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
    EXPECT_LT(glm::length(building - *expected->surfacePoint), 1e-3) << "the surface under the click";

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
