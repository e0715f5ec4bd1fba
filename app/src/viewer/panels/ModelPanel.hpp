#pragma once

#include <vector>

#include <QTimer>

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace bauvox::app {

class ColourButton;
class NumberSlider;

/// The hidden-part patterns that hide exactly the parts of @p mesh flagged in @p hidden (one flag
/// per part): an IFC class name where every part of that class is hidden, the part ids of the
/// rest. Entries of @p previous that match no part of the mesh are kept (they may name parts of
/// another version of the model).
std::vector<std::string> hiddenPartPatterns(const Mesh& mesh, const std::vector<bool>& hidden,
                                            const std::vector<std::string>& previous);

/// "Model": the building model's file and its parts in a tree, grouped by storey or by IFC class,
/// with a check box each: unchecking hides a part (it neither draws nor ends rays), so a storey or
/// the roof can be taken away to look inside (the cutaway of the seed's daylight example); and the
/// model's material (its shading, optionally one colour for the whole model).
class ModelPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit ModelPanel(SceneDocument& document, QWidget* parent = nullptr);

    QTreeWidget* tree() const noexcept { return tree_; }
    /// 0: by storey, 1: by class.
    QComboBox* grouping() const noexcept { return groupBy_; }

signals:
    /// The "Load model…" button was pressed.
    void loadModelRequested();

protected:
    void showValues() override;

private:
    void rebuildTree();
    void updateChecks();
    void commitChecks();

    QLabel* file_;
    QComboBox* groupBy_;
    QTreeWidget* tree_;
    QLabel* summary_;
    QCheckBox* overrideColour_;
    ColourButton* colour_;
    NumberSlider* material_[4];
    const Mesh* shownMesh_ = nullptr;
    int shownGrouping_ = -1;
    bool updatingTree_ = false;
    QTimer commitTimer_;
};

}  // namespace bauvox::app
