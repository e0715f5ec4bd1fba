#include "viewer/panels/LayerPanels.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStyle>
#include <QTimer>
#include <QToolButton>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneSchema.hpp"
#include "bauvox/core/TimeLine.hpp"
#include "viewer/LayerPlacement.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/widgets/NumberSlider.hpp"

namespace bauvox::app {

namespace {

/// A word-wrapped label for a QFormLayout row that gives its height for its current width as its
/// size hint rather than through heightForWidth. Qt 6.4's QFormLayout::heightForWidth (used as soon
/// as one row has a height-for-width item) indexes its rows with the positions hidden rows had when
/// they were last shown and writes past its array (valgrind: "Invalid write" in
/// QFormLayout::heightForWidth); the heap corruption crashed later viewer tests at random.
class FormWrappedLabel : public QLabel {
public:
    explicit FormWrappedLabel(QWidget* parent) : QLabel(parent) { setWordWrap(true); }
    bool hasHeightForWidth() const override { return false; }
    QSize sizeHint() const override { return {minimumSizeHint().width(), heightFor(width())}; }
    QSize minimumSizeHint() const override { return {QLabel::minimumSizeHint().width(), text().isEmpty() ? 0 : heightFor(width())}; }

protected:
    void resizeEvent(QResizeEvent* event) override {
        QLabel::resizeEvent(event);
        // A new width may need another number of lines: ask the layout again.
        if (heightFor(width()) != height()) updateGeometry();
    }

private:
    int heightFor(int w) const { return text().isEmpty() ? 0 : QLabel::heightForWidth(std::max(w, 120)); }
};

}  // namespace

QString renderModeLabel(RenderMode mode) {
    const std::string_view label = traits(mode).label;
    return QString::fromUtf8(label.data(), static_cast<qsizetype>(label.size()));
}

// ------------------------------------------------------------------ Shader

ShaderPanel::ShaderPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Shader, parent) {
    auto* form = form_ = new QFormLayout;
    content()->addLayout(form);
    name_ = new QLineEdit(this);
    form->addRow(tr("Name"), name_);
    connect(name_, &QLineEdit::editingFinished, this, [this] {
        const std::string name = name_->text().trimmed().toStdString();
        const VolumeLayer* l = layer();
        if (!l || name == l->name) return;
        const auto& layers = document_.scene().volumes;
        const bool taken = std::any_of(layers.begin(), layers.end(), [&](const VolumeLayer& other) { return other.name == name; });
        if (name.empty() || taken) {
            name_->setText(QString::fromStdString(l->name));  // names must be unique and non-empty
            return;
        }
        const std::string old = l->name;
        // Derived layers' expressions name layers too: they are rewritten first, since a name an
        // expression cannot hold (one with a '"') refuses the rename.
        std::vector<std::string> expressions;
        try {
            for (const VolumeLayer& v : layers) expressions.push_back(v.derived() ? renameLayerInExpression(v.expression, old, name) : std::string());
        } catch (const Error& e) {
            name_->setText(QString::fromStdString(l->name));
            name_->setToolTip(QString::fromStdString(e.what()));
            return;
        }
        name_->setToolTip(QString());
        // Conditions, clips and derived layers name layers: they follow the rename.
        editScene(tr("Rename layer"), [&](Scene& s) {
            s.volumes[layerIndex()].name = name;
            for (std::size_t i = 0; i < s.volumes.size(); ++i) {
                VolumeLayer& v = s.volumes[i];
                if (v.derived()) v.expression = expressions[i];
                if (v.gridLayer == old) v.gridLayer = name;
                for (LayerCondition& c : v.conditions) {
                    if (c.layer == old) c.layer = name;
                }
            }
            for (ClipPlane& p : s.clipping.planes) std::replace(p.layers.begin(), p.layers.end(), old, name);
            if (s.clipping.box) std::replace(s.clipping.box->layers.begin(), s.clipping.box->layers.end(), old, name);
        });
    });

    // A derived layer's expression: checked as it is typed, applied when it is finished and sound.
    expression_ = new QLineEdit(this);
    expression_->setPlaceholderText(tr("e.g. abs(temperature - reference) or mask(speed, 0.2, 1)"));
    expression_->setToolTip(tr("An expression of other layers, sampled at each building point: numbers, layer names "
                               "(in double quotes if they have spaces), + - * /, abs, min, max, mask(a, lo, hi), "
                               "grad, laplacian, prev(a[, k]) and rate. Enter applies it."));
    insert_ = new QToolButton(this);
    insert_->setText(tr("Insert"));
    insert_->setPopupMode(QToolButton::InstantPopup);
    insert_->setToolTip(tr("Insert a layer's name or a function at the cursor"));
    auto* insertMenu = new QMenu(insert_);
    insert_->setMenu(insertMenu);
    connect(insertMenu, &QMenu::aboutToShow, this, [this, insertMenu] { fillInsertMenu(insertMenu); });
    auto* expressionRow = new QHBoxLayout;
    expressionRow->addWidget(expression_, 1);
    expressionRow->addWidget(insert_);
    expressionRowWidget_ = new QWidget(this);
    expressionRowWidget_->setLayout(expressionRow);
    expressionRow->setContentsMargins(0, 0, 0, 0);
    form->addRow(tr("Expression"), expressionRowWidget_);
    expressionProblem_ = new FormWrappedLabel(this);
    expressionProblem_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    expressionProblem_->setStyleSheet(QStringLiteral("color: #b00020;"));
    form->addRow(QString(), expressionProblem_);
    connect(expression_, &QLineEdit::textEdited, this, [this] { showExpressionProblem(checkExpression(expression_->text())); });
    connect(expression_, &QLineEdit::editingFinished, this, &ShaderPanel::commitExpression);

    visible_ = new QCheckBox(tr("shown"), this);
    form->addRow(tr("Visible"), visible_);
    connect(visible_, &QCheckBox::toggled, this, [this](bool on) {
        editLayer(on ? tr("Show layer") : tr("Hide layer"), [&](VolumeLayer& v) { v.visible = on; });
    });

    mode_ = new QComboBox(this);
    auto* model = new QStandardItemModel(mode_);
    for (RenderMode m : allRenderModes()) {
        auto* item = new QStandardItem(renderModeLabel(m));
        item->setData(static_cast<int>(m), Qt::UserRole);
        model->appendRow(item);
    }
    mode_->setModel(model);
    form->addRow(tr("Mode"), mode_);
    connect(mode_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (index < 0) return;
        const auto m = static_cast<RenderMode>(mode_->itemData(index, Qt::UserRole).toInt());
        editLayer(tr("Render mode"), [&](VolumeLayer& v) { v.mode = m; });
    });

    rgbaOperator_ = new QComboBox(this);
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) rgbaOperator_->addItem(tr(t.label.data()), static_cast<int>(t.op));
    rgbaOperator_->setToolTip(tr("How this layer combines with the layers below it in the list: merge (order-free) or "
                                 "Porter-Duff over, in, out, atop, xor. Hits that end rays (boundary, cross-section) are not combined."));
    form->addRow(tr("Operator"), rgbaOperator_);
    connect(rgbaOperator_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (index < 0) return;
        const auto op = static_cast<RgbaOperator>(rgbaOperator_->itemData(index).toInt());
        editLayer(tr("RGBA operator"), [&](VolumeLayer& v) { v.rgbaOperator = op; });
    });

    dataRange_ = new QCheckBox(tr("the data's range"), this);
    form->addRow(tr("Value range"), dataRange_);
    min_ = new NumberSlider(this);
    max_ = new NumberSlider(this);
    form->addRow(tr("from"), min_);
    form->addRow(tr("to"), max_);
    connect(dataRange_, &QCheckBox::toggled, this, [this](bool automatic) {
        const std::array<double, 2> range{min_->value(), max_->value()};
        editLayer(tr("Value range"), [&](VolumeLayer& v) {
            if (automatic) v.valueRange.reset();
            else v.valueRange = range;
        });
    });
    connect(min_, &NumberSlider::valueEdited, this, [this](double, bool dragging) { editRange(dragging); });
    connect(max_, &NumberSlider::valueEdited, this, [this](double, bool dragging) { editRange(dragging); });

    // The scene's time bar runs the time; a layer follows it with an offset or is frozen at a step.
    timeOffset_ = new QDoubleSpinBox(this);
    timeOffset_->setDecimals(3);
    timeOffset_->setRange(schema::kTimeOffset.min, schema::kTimeOffset.max);
    timeOffset_->setKeyboardTracking(false);
    timeOffset_->setToolTip(tr("Added to the scene's time, in the layer's time unit (seconds, or steps)"));
    form->addRow(tr("Time offset"), timeOffset_);
    frozen_ = new QCheckBox(tr("frozen at step"), this);
    frozenStep_ = new QSpinBox(this);
    auto* frozenRow = new QHBoxLayout;
    frozenRow->addWidget(frozen_);
    frozenRow->addWidget(frozenStep_, 1);
    form->addRow(tr("Time"), frozenRow);
    time_ = new FormWrappedLabel(this);  // its text changes with the time: it must not widen the panel
    form->addRow(QString(), time_);
    connect(timeOffset_, &QDoubleSpinBox::valueChanged, this, [this](double offset) {
        editLayer(tr("Time offset"), [&](VolumeLayer& v) { v.time.offset = offset; }, QStringLiteral("time offset"));
    });
    connect(frozen_, &QCheckBox::toggled, this, [this](bool frozen) {
        // Freezing keeps the step shown now.
        const std::size_t shown = document_.layerTimeStep(layerIndex());
        editLayer(frozen ? tr("Freeze the layer") : tr("Follow the time line"), [&](VolumeLayer& v) {
            if (frozen) v.time.frozenStep = shown;
            else v.time.frozenStep.reset();
        });
    });
    connect(frozenStep_, &QSpinBox::valueChanged, this, [this](int step) {
        if (!frozen_->isChecked()) return;
        editLayer(tr("Frozen step"), [&](VolumeLayer& v) { v.time.frozenStep = static_cast<std::size_t>(step); }, QStringLiteral("frozen step"));
    });

    scaleAutomatic_ = new QCheckBox(tr("automatic (the brightest line along each axis reaches the top of the range)"), this);
    connect(scaleAutomatic_, &QCheckBox::toggled, this, [this](bool automatic) {
        const double shown = scale_->value();
        editLayer(tr("Accumulation scale"), [&](VolumeLayer& v) {
            if (automatic) v.accumulation.scale.reset();
            else v.accumulation.scale = shown;
        });
    });
    form->addRow(QString(), scaleAutomatic_);
    scale_ = new QDoubleSpinBox(this);
    scale_->setDecimals(4);
    scale_->setRange(1e-4, 1e6);
    scale_->setKeyboardTracking(false);
    scale_->setSuffix(tr(" 1/m"));
    scale_->setToolTip(tr("The transfer function sees scale × the integral of the value along the ray (value × metres)"));
    scaleLabel_ = new QLabel(tr("Accumulation scale"), this);
    form->addRow(scaleLabel_, scale_);
    connect(scale_, &QDoubleSpinBox::valueChanged, this, [this](double s) {
        editLayer(tr("Accumulation scale"), [&](VolumeLayer& v) { v.accumulation.scale = s; }, QStringLiteral("accumulation"));
    });

    cloudLighting_ = new QCheckBox(tr("lit by the gradient (Surface material)"), this);
    form->addRow(QString(), cloudLighting_);
    connect(cloudLighting_, &QCheckBox::toggled, this, [this](bool on) {
        editLayer(tr("Cloud lighting"), [&](VolumeLayer& v) { v.cloud.lighting = on; });
    });
    cloudStep_ = new QDoubleSpinBox(this);
    cloudStep_->setRange(schema::kCloudReferenceStep.min, schema::kCloudReferenceStep.max);
    cloudStep_->setDecimals(4);
    cloudStep_->setSingleStep(0.005);
    cloudStep_->setSuffix(tr(" m"));
    cloudStep_->setSpecialValueText(tr("the voxel spacing"));
    cloudStep_->setKeyboardTracking(false);
    cloudStep_->setToolTip(tr("The path length the transfer function's opacity refers to; the picture does not change with "
                              "the step width"));
    cloudStepLabel_ = new QLabel(tr("Opacity per"), this);
    form->addRow(cloudStepLabel_, cloudStep_);
    connect(cloudStep_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        editLayer(tr("Cloud opacity length"), [&](VolumeLayer& l) { l.cloud.referenceStep = v; }, QStringLiteral("cloud-step"));
    });

    info_ = new QLabel(this);
    info_->setWordWrap(true);
    info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    content()->addWidget(info_);
}

QString ShaderPanel::checkExpression(const QString& text) const {
    const VolumeLayer* l = layer();
    if (!l || !l->derived()) return {};
    Scene candidate = document_.scene();
    candidate.volumes[layerIndex()].expression = text.trimmed().toStdString();
    if (candidate.volumes[layerIndex()].expression.empty()) return tr("A derived layer needs an expression.");
    const auto problem = findDerivedLayerProblem(candidate);
    if (!problem) return {};
    QString message = QString::fromStdString(problem->message);
    // The edit can break another layer (a cycle closes there, or its derivative now reads a derived layer).
    if (problem->layer != layerIndex()) message = tr("in layer \"%1\": %2").arg(QString::fromStdString(candidate.volumes[problem->layer].name), message);
    return message;
}

void ShaderPanel::showExpressionProblem(const QString& problem) {
    expressionProblem_->setText(problem);
    form_->setRowVisible(expressionProblem_, !problem.isEmpty());
}

void ShaderPanel::commitExpression() {
    const VolumeLayer* l = layer();
    if (!l || !l->derived()) return;
    const std::string text = expression_->text().trimmed().toStdString();
    const QString problem = checkExpression(expression_->text());
    showExpressionProblem(problem);
    // An unsound expression stays in the field to be mended; the scene keeps the last sound one.
    if (!problem.isEmpty() || text == l->expression) return;
    editLayer(tr("Edit expression"), [&](VolumeLayer& v) { v.expression = text; });
}

void ShaderPanel::fillInsertMenu(QMenu* menu) {
    menu->clear();
    const VolumeLayer* l = layer();
    if (!l) return;
    const auto insert = [this](const QString& text, int cursorBack) {
        expression_->insert(text);
        expression_->setCursorPosition(expression_->cursorPosition() - cursorBack);
        expression_->setFocus();
        showExpressionProblem(checkExpression(expression_->text()));
    };
    menu->addSection(tr("Layers"));
    for (const VolumeLayer& other : document_.scene().volumes) {
        if (other.name == l->name) continue;
        QString text;
        try {
            text = QString::fromStdString(expressionLayerName(other.name));
        } catch (const Error&) {
            continue;  // a name with a '"' cannot be written in an expression
        }
        menu->addAction(QString::fromStdString(other.name) + (other.derived() ? tr("  (derived)") : QString()), this,
                        [insert, text] { insert(text, 0); });
    }
    menu->addSection(tr("Functions"));
    // Each inserted with its parentheses, the cursor left where the first argument goes.
    const std::pair<const char*, int> functions[] = {{"abs()", 1},          {"min(, )", 3},    {"max(, )", 3}, {"mask(, lo, hi)", 9},
                                                     {"grad()", 1},         {"laplacian()", 1}, {"prev()", 1},  {"rate()", 1}};
    for (const auto& [text, back] : functions) {
        menu->addAction(QString::fromLatin1(text), this, [insert, text = QString::fromLatin1(text), back = back] { insert(text, back); });
    }
}

void ShaderPanel::editRange(bool dragging) {
    double lo = min_->value(), hi = max_->value();
    // The transfer function needs min < max: the end being moved stops just short of the other.
    if (!(lo < hi)) {
        const double gap = std::max(std::abs(hi) * 1e-6, 1e-9);
        if (sender() == min_) lo = hi - gap;
        else hi = lo + gap;
    }
    const std::array<double, 2> range{lo, hi};
    editLayer(tr("Value range"), [&](VolumeLayer& v) { v.valueRange = range; }, QStringLiteral("range"), dragging);
}

void ShaderPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    name_->setText(QString::fromStdString(l->name));
    // While the field is being edited, the scene's expression does not overwrite what is typed.
    if (!expression_->hasFocus() || shownExpressionLayer_ != layerIndex()) {
        expression_->setText(QString::fromStdString(l->expression));
        showExpressionProblem(QString());
    }
    shownExpressionLayer_ = layerIndex();
    form_->setRowVisible(expressionRowWidget_, l->derived());
    form_->setRowVisible(expressionProblem_, l->derived() && !expressionProblem_->text().isEmpty());
    visible_->setChecked(l->visible);
    const std::optional<LayerGridInfo> grid = document_.layerGrid(layerIndex());
    for (int i = 0; i < mode_->count(); ++i) {
        if (static_cast<RenderMode>(mode_->itemData(i, Qt::UserRole).toInt()) == l->mode) mode_->setCurrentIndex(i);
    }
    rgbaOperator_->setCurrentIndex(rgbaOperator_->findData(static_cast<int>(l->rgbaOperator)));
    // Only what is laid along the ray is combined; a boundary or cross-section hit ends the ray.
    rgbaOperator_->setEnabled(traits(l->mode).isUnbounded());
    const std::array<double, 2> shown = document_.layerValueRange(layerIndex());
    double lo = shown[0], hi = shown[1];
    if (grid) {
        const ValueRange range = document_.layerDataRange(layerIndex());
        if (range.valid()) {
            lo = std::min(lo, range.min);
            hi = std::max(hi, range.max);
        }
    }
    const double pad = (hi - lo) * 0.1 + 1e-9;
    for (NumberSlider* s : {min_, max_}) s->setSpan(lo - pad, hi + pad, unitSuffix(grid ? grid->unit : std::string()));
    min_->setValue(shown[0]);
    max_->setValue(shown[1]);
    dataRange_->setChecked(!l->valueRange.has_value());

    const std::size_t steps = grid ? grid->timeStepCount : 1;
    timeOffset_->setValue(l->time.offset);
    frozen_->setChecked(l->time.frozenStep.has_value());
    frozenStep_->setRange(0, static_cast<int>(steps) - 1);
    frozenStep_->setValue(static_cast<int>(l->time.frozenStep.value_or(document_.layerTimeStep(layerIndex()))));
    frozenStep_->setEnabled(l->time.frozenStep.has_value() && steps > 1);
    for (QWidget* w : {static_cast<QWidget*>(timeOffset_), static_cast<QWidget*>(frozen_)}) w->setEnabled(steps > 1);
    QString timeText = steps == 1 ? tr("one step") : tr("%1 steps").arg(steps);
    if (const auto r = document_.resolvedLayer(layerIndex()); r && steps > 1) {
        const QString unit = QString::fromUtf8(timeUnitSymbol(r->timeUnit).data());
        timeText = r->timeBlend > 0.0 ? tr("t = %1 %2: steps %3 and %4 blended %5 : %6 (of %7)")
                                            .arg(r->time, 0, 'g', 6).arg(unit).arg(r->timeStep).arg(r->blendStep)
                                            .arg(1.0 - r->timeBlend, 0, 'f', 2).arg(r->timeBlend, 0, 'f', 2).arg(steps)
                                      : tr("t = %1 %2: step %3 of %4").arg(r->time, 0, 'g', 6).arg(unit).arg(r->timeStep).arg(steps);
        if (r->frozen) timeText += tr(" (frozen)");
    }
    time_->setText(timeText);

    const RenderModeTraits& mode = traits(l->mode);
    const bool accumulation = mode.uses(kSettingAccumulation);
    const auto resolved = document_.resolvedLayer(layerIndex());
    scale_->setValue(resolved ? resolved->accumulationScale : l->accumulation.scale.value_or(1.0));
    scale_->setEnabled(l->accumulation.scale.has_value());
    scaleAutomatic_->setChecked(!l->accumulation.scale.has_value());
    scale_->setVisible(accumulation);
    scaleLabel_->setVisible(accumulation);
    scaleAutomatic_->setVisible(accumulation);
    const bool cloud = mode.uses(kSettingCloud);
    cloudLighting_->setChecked(l->cloud.lighting);
    cloudStep_->setValue(l->cloud.referenceStep);
    for (QWidget* w : {static_cast<QWidget*>(cloudLighting_), static_cast<QWidget*>(cloudStep_), static_cast<QWidget*>(cloudStepLabel_)}) {
        w->setVisible(cloud);
    }

    QString info;
    if (l->derived()) {
        // Its grid is another layer's; which one is known once the expression is evaluated.
        const std::optional<std::size_t> gridLayer = document_.derivedGridLayer(layerIndex());
        info = gridLayer ? tr("Derived layer, evaluated on the grid of \"%1\"").arg(QString::fromStdString(document_.scene().volumes[*gridLayer].name))
                    : tr("Derived layer");
    } else {
        info = tr("File: %1").arg(QString::fromStdString(l->file.filename().string()));
        if (!l->grid.empty()) info += tr(" · grid %1").arg(QString::fromStdString(l->grid));
    }
    if (grid) {
        const auto& d = grid->dims;
        const auto& s = grid->spacing;
        info += tr("\n%1 × %2 × %3 voxels of %4, spacing %5 × %6 × %7 m")
                    .arg(d[0])
                    .arg(d[1])
                    .arg(d[2])
                    .arg(QString::fromUtf8(scalarTypeName(grid->scalarType).data()))
                    .arg(s.x, 0, 'g', 4)
                    .arg(s.y, 0, 'g', 4)
                    .arg(s.z, 0, 'g', 4);
        if (grid->bricked) {
            info += tr("\nkept only as bricks (a sparse OpenVDB grid): %1 stored bricks of %2³, %3 MiB")
                        .arg(grid->storedBricks)
                        .arg(kBrickSize)
                        .arg(static_cast<double>(grid->storedBytes) / (1024.0 * 1024.0), 0, 'f', 1);
        }
        const ValueRange range = document_.layerDataRange(layerIndex());
        if (range.valid()) {
            info += tr("\ndata from %1 to %2 %3").arg(range.min, 0, 'g', 5).arg(range.max, 0, 'g', 5).arg(QString::fromStdString(grid->unit));
        } else {
            info += tr("\nthe shown step holds no data");
        }
        if (const QString error = document_.layerError(layerIndex()); !error.isEmpty()) info += QStringLiteral("\n") + error;
    } else if (const QString error = document_.layerError(layerIndex()); !error.isEmpty()) {
        info += QStringLiteral("\n") + error;
    } else {
        info += tr("\n(loading…)");
    }
    info_->setText(info);
}

// ------------------------------------------------------------------ Location

LocationPanel::LocationPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Location, parent) {
    auto* grid = new QGridLayout;
    content()->addLayout(grid);
    const QStringList rows{tr("Move"), tr("Rotate"), tr("Scale")};
    const QStringList axes{QStringLiteral("x"), QStringLiteral("y"), QStringLiteral("z")};
    for (int a = 0; a < 3; ++a) grid->addWidget(new QLabel(axes[a], this), 0, a + 1, Qt::AlignHCenter);
    for (int r = 0; r < 3; ++r) {
        grid->addWidget(new QLabel(rows[r], this), r + 1, 0);
        for (int a = 0; a < 3; ++a) {
            auto* box = new QDoubleSpinBox(this);
            box->setKeyboardTracking(false);
            box->setAccelerated(true);
            if (r == 0) {
                box->setRange(-1e5, 1e5);
                box->setDecimals(3);
                box->setSingleStep(0.05);
                box->setSuffix(QStringLiteral(" m"));
            } else if (r == 1) {
                box->setRange(-360.0, 360.0);
                box->setDecimals(2);
                box->setSingleStep(1.0);
                box->setSuffix(QStringLiteral("°"));
                box->setWrapping(true);
            } else {
                box->setRange(1e-4, 1e4);
                box->setDecimals(4);
                box->setSingleStep(0.01);
            }
            fields_[r * 3 + a] = box;
            grid->addWidget(box, r + 1, a + 1);
            const int index = r * 3 + a;
            connect(box, &QDoubleSpinBox::valueChanged, this, [this, index] { commit(index); });
        }
    }
    uniform_ = new QCheckBox(tr("uniform scale"), this);
    uniform_->setChecked(true);
    grid->addWidget(uniform_, 4, 1, 1, 3);
    reset_ = new QPushButton(tr("Reset placement"), this);
    grid->addWidget(reset_, 5, 1, 1, 3);
    connect(reset_, &QPushButton::clicked, this, [this] {
        editLayer(tr("Reset placement"), [](VolumeLayer& v) { v.transform = glm::dmat4(1.0); });
    });
    matrix_ = new QLabel(this);
    matrix_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    QFont mono = matrix_->font();
    mono.setFamily(QStringLiteral("monospace"));
    matrix_->setFont(mono);
    content()->addWidget(matrix_);
    addNote(tr("Applied after the volume's registration (its file's local → building transform). Rotation and scale "
               "turn about the volume's centre; rotations apply about x, then y, then z."));
}

glm::dvec3 LocationPanel::pivot() const {
    const auto grid = document_.layerGrid(layerIndex());
    if (!grid) return glm::dvec3(0.0);
    return glm::dvec3(document_.layerLocalToBuilding(layerIndex()) * glm::dvec4(grid->localBounds.center(), 1.0));
}

void LocationPanel::commit(int changedField) {
    if (refreshing() || !layer()) return;
    if (uniform_->isChecked() && changedField >= 6) {
        // Keep the three factors equal: the edited one sets the others.
        const double s = fields_[changedField]->value();
        for (int i = 6; i < 9; ++i) {
            const QSignalBlocker block(fields_[i]);
            fields_[i]->setValue(s);
        }
    }
    Placement p;
    for (int a = 0; a < 3; ++a) {
        p.translation[a] = fields_[a]->value();
        p.rotationDegrees[a] = fields_[3 + a]->value();
        p.scale[a] = fields_[6 + a]->value();
    }
    const glm::dmat4 transform = composePlacement(p, pivot());
    editLayer(tr("Move the layer"), [&](VolumeLayer& v) { v.transform = transform; }, QStringLiteral("location"));
}

void LocationPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    const auto placement = decomposePlacement(l->transform, pivot());
    for (QDoubleSpinBox* box : fields_) box->setEnabled(placement.has_value());
    if (placement) {
        for (int a = 0; a < 3; ++a) {
            fields_[a]->setValue(placement->translation[a]);
            fields_[3 + a]->setValue(placement->rotationDegrees[a]);
            fields_[6 + a]->setValue(placement->scale[a]);
        }
    }
    QString text = placement ? tr("Transform (row-major):\n") : tr("The transform has shear or a mirror and is shown as it is;\n"
                                                                   "Reset placement replaces it.\n");
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) text += QStringLiteral("%1 ").arg(l->transform[c][r], 9, 'f', 4);
        text += QStringLiteral("\n");
    }
    matrix_->setText(text.trimmed());
}

}  // namespace bauvox::app
