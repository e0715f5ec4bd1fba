#pragma once

#include <map>
#include <vector>

#include "bauvox/core/LayerRegistration.hpp"
#include "viewer/panels/ScenePanel.hpp"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace bauvox::app {

class RenderView;

/// "Registration": places a layer by control points, as the prototype did: pairs of a point in the
/// volume's own frame and the same point in the building. Points are typed in, loaded from a CSV or
/// JSON file, or picked in the view (a click on the model gives the building point, a click on the
/// layer — its boundary or cut, or where the ray enters its box — the local one). The residual of
/// every point and the RMS are shown as the points are edited (registerControlPoints, with
/// leave-one-out suspects); Apply stores the points in the layer's `registration`, and the
/// estimated transform then places the volume (one undo step).
class RegistrationPanel : public ScenePanel {
    Q_OBJECT
public:
    RegistrationPanel(SceneDocument& document, RenderView* view, QWidget* parent = nullptr);

    QTableWidget* table() const noexcept { return table_; }
    QComboBox* modelCombo() const noexcept { return model_; }
    QPushButton* applyButton() const noexcept { return apply_; }
    QLabel* summary() const noexcept { return summary_; }

    /// The points being edited for the bound layer (not yet applied).
    const std::vector<ControlPoint>& draft() const;
    /// Replaces the draft (what loading a file or picking does) and re-estimates.
    void setDraft(std::vector<ControlPoint> points);
    /// Sets the local (@p local true) or building coordinates of draft point @p row.
    void setPointCoordinates(int row, bool local, const glm::dvec3& position);

    /// Loads control points from a CSV or JSON file into the draft. @throws FileError.
    void loadPoints(const QString& file);

protected:
    void showValues() override;

private:
    struct Draft {
        RegistrationModel model = RegistrationModel::Similarity;
        std::vector<ControlPoint> points;
        /// True once the user changed it: the layer's own registration no longer replaces it.
        bool edited = false;
    };
    Draft& current();
    const Draft& current() const;
    void fillTable();
    void estimate();
    void pick(bool local);

    RenderView* view_;
    QComboBox* model_;
    QTableWidget* table_;
    QLabel* summary_;
    QPushButton* apply_;
    QPushButton* remove_;
    /// Per layer name (names are unique; indices move when layers are reordered).
    std::map<std::string, Draft> drafts_;
    bool fillingTable_ = false;
};

}  // namespace bauvox::app
