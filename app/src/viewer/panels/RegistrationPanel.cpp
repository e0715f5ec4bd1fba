#include "viewer/panels/RegistrationPanel.hpp"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTableWidget>

#include <glm/matrix.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/registration/ControlPointReader.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

namespace {

/// Residuals first: they are what one looks at while picking.
enum Column { kName, kResidual, kLeaveOneOut, kLocalX, kLocalY, kLocalZ, kBuildingX, kBuildingY, kBuildingZ, kColumns };

QString millimetres(double metres) {
    return std::isfinite(metres) ? QStringLiteral("%1 mm").arg(metres * 1000.0, 0, 'f', metres < 0.1 ? 2 : 1) : QStringLiteral("–");
}

}  // namespace

RegistrationPanel::RegistrationPanel(SceneDocument& document, RenderView* view, QWidget* parent)
    : ScenePanel(document, ParameterGroup::Registration, parent), view_(view) {
    addNote(tr("Pairs of points: where a marker sits in the volume's own frame (local) and in the building. "
               "The estimated transform replaces the volume file's own placement; Location still applies "
               "after it."));
    auto* form = new QFormLayout;
    model_ = new QComboBox(this);
    for (RegistrationModel m : allRegistrationModels()) {
        model_->addItem(QString::fromUtf8(registrationModelName(m).data()), static_cast<int>(m));
    }
    model_->setToolTip(tr("rigid: turn and move; similarity: also a uniform scale; affine: any linear map (4 points "
                          "not in one plane)"));
    form->addRow(tr("Model"), model_);
    content()->addLayout(form);
    connect(model_, &QComboBox::activated, this, [this](int i) {
        current().model = static_cast<RegistrationModel>(model_->itemData(i).toInt());
        current().edited = true;
        estimate();
    });

    table_ = new QTableWidget(0, kColumns, this);
    table_->setHorizontalHeaderLabels({tr("name"), tr("residual"), tr("left out"), tr("local x"), tr("y"), tr("z"),
                                       tr("building x"), tr("y"), tr("z")});
    table_->setToolTip(tr("residual: how far the estimate puts the point from its building position; left out: the same "
                          "when the transform is estimated from the other points only (a mis-picked point stands out)"));
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setMinimumHeight(170);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    content()->addWidget(table_);
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (fillingTable_) return;
        const auto row = static_cast<std::size_t>(item->row());
        auto& points = current().points;
        if (row >= points.size()) return;
        ControlPoint& p = points[row];
        if (item->column() == kName) {
            p.name = item->text().trimmed().toStdString();
        } else if (item->column() >= kLocalX && item->column() <= kBuildingZ) {
            bool ok = false;
            const double v = item->text().toDouble(&ok);
            const int c = item->column();
            if (ok && std::isfinite(v)) (c <= kLocalZ ? p.local[c - kLocalX] : p.building[c - kBuildingX]) = v;
        }
        current().edited = true;
        estimate();
    });

    auto* buttons = new QGridLayout;
    auto* add = new QPushButton(tr("Add point"), this);
    auto* removePoint = new QPushButton(tr("Remove point"), this);
    auto* pickBuilding = new QPushButton(tr("Pick on the model"), this);
    pickBuilding->setToolTip(tr("The next click in the view gives the selected point's building coordinates"));
    auto* pickLocal = new QPushButton(tr("Pick on the layer"), this);
    pickLocal->setToolTip(tr("The next click in the view gives the selected point's local coordinates: where the ray "
                             "meets this layer's boundary or cut, or enters its box"));
    auto* load = new QPushButton(tr("Load points…"), this);
    auto* save = new QPushButton(tr("Save points…"), this);
    buttons->addWidget(add, 0, 0);
    buttons->addWidget(removePoint, 0, 1);
    buttons->addWidget(pickBuilding, 1, 0);
    buttons->addWidget(pickLocal, 1, 1);
    buttons->addWidget(load, 2, 0);
    buttons->addWidget(save, 2, 1);
    content()->addLayout(buttons);
    connect(add, &QPushButton::clicked, this, [this] {
        auto& points = current().points;
        ControlPoint p;
        for (int n = static_cast<int>(points.size()) + 1;; ++n) {
            p.name = QStringLiteral("P%1").arg(n).toStdString();
            if (std::none_of(points.begin(), points.end(), [&](const ControlPoint& q) { return q.name == p.name; })) break;
        }
        points.push_back(p);
        current().edited = true;
        fillTable();
        table_->selectRow(static_cast<int>(points.size()) - 1);
        estimate();
    });
    connect(removePoint, &QPushButton::clicked, this, [this] {
        const int row = table_->currentRow();
        auto& points = current().points;
        if (row < 0 || row >= static_cast<int>(points.size())) return;
        points.erase(points.begin() + row);
        current().edited = true;
        fillTable();
        estimate();
    });
    connect(pickBuilding, &QPushButton::clicked, this, [this] { pick(false); });
    connect(pickLocal, &QPushButton::clicked, this, [this] { pick(true); });
    const QString filter = tr("Control points (*.csv *.txt *.json);;All files (*)");
    connect(load, &QPushButton::clicked, this, [this, filter] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Load control points"), QString(), filter);
        if (file.isEmpty()) return;
        try {
            loadPoints(file);
        } catch (const Error& e) {
            QMessageBox::warning(this, tr("Load control points"), QString::fromStdString(e.what()));
        }
    });
    connect(save, &QPushButton::clicked, this, [this, filter] {
        QString file = QFileDialog::getSaveFileName(this, tr("Save control points"), QString(), tr("CSV (*.csv)"));
        if (file.isEmpty()) return;
        if (!file.contains('.')) file += QStringLiteral(".csv");
        try {
            registration::writeControlPointsCsv(file.toStdString(), current().points);
        } catch (const Error& e) {
            QMessageBox::warning(this, tr("Save control points"), QString::fromStdString(e.what()));
        }
    });

    summary_ = new QLabel(this);
    summary_->setWordWrap(true);
    content()->addWidget(summary_);
    auto* applyRow = new QHBoxLayout;
    apply_ = new QPushButton(tr("Apply"), this);
    apply_->setToolTip(tr("Place the layer by these control points (saved with the scene)"));
    remove_ = new QPushButton(tr("Remove registration"), this);
    remove_->setToolTip(tr("Place the layer by its file's own transform again"));
    applyRow->addWidget(apply_);
    applyRow->addWidget(remove_);
    applyRow->addStretch(1);
    content()->addLayout(applyRow);
    connect(apply_, &QPushButton::clicked, this, [this] {
        const LayerRegistration r{current().model, current().points};
        editLayer(tr("Register by control points"), [&](VolumeLayer& v) { v.registration = r; });
        current().edited = false;
    });
    connect(remove_, &QPushButton::clicked, this, [this] {
        editLayer(tr("Remove the registration"), [](VolumeLayer& v) { v.registration.reset(); });
    });
}

RegistrationPanel::Draft& RegistrationPanel::current() {
    const VolumeLayer* l = layer();
    return drafts_[l ? l->name : std::string()];
}

const RegistrationPanel::Draft& RegistrationPanel::current() const {
    return const_cast<RegistrationPanel*>(this)->current();
}

const std::vector<ControlPoint>& RegistrationPanel::draft() const { return current().points; }

void RegistrationPanel::setDraft(std::vector<ControlPoint> points) {
    current().points = std::move(points);
    current().edited = true;
    fillTable();
    estimate();
}

void RegistrationPanel::setPointCoordinates(int row, bool local, const glm::dvec3& position) {
    auto& points = current().points;
    if (row < 0 || row >= static_cast<int>(points.size())) return;
    (local ? points[static_cast<std::size_t>(row)].local : points[static_cast<std::size_t>(row)].building) = position;
    current().edited = true;
    fillTable();
    table_->selectRow(row);
    estimate();
}

void RegistrationPanel::loadPoints(const QString& file) {
    const registration::ControlPointFile loaded = registration::readControlPoints(file.toStdString());
    if (loaded.model) current().model = *loaded.model;
    setDraft(loaded.points);
}

void RegistrationPanel::pick(bool local) {
    if (!view_ || !layer()) return;
    const int row = table_->currentRow();
    if (row < 0) {
        summary_->setText(tr("Select a point in the table first (or add one)."));
        return;
    }
    const std::size_t index = layerIndex();
    const std::string name = layer()->name;
    view_->requestPick(local ? tr("Click on %1 for point %2's local position").arg(QString::fromStdString(name)).arg(row + 1)
                             : tr("Click on the model for point %1's building position").arg(row + 1),
                       [this, local, row, index, name](const ValueProbe::Result& result) {
                           if (!layer() || layer()->name != name) return;
                           if (!local) {
                               // The surface the click selects: a pane's glass, not the wall behind it.
                               if (const auto point = result.selectedPoint()) setPointCoordinates(row, false, *point);
                               else summary_->setText(tr("Nothing under that click."));
                               return;
                           }
                           const auto it = std::find_if(result.layers.begin(), result.layers.end(),
                                                        [&](const ValueProbe::LayerValue& v) { return v.sceneIndex == index; });
                           if (it == result.layers.end() || !it->layerPoint) {
                               summary_->setText(tr("The click did not meet the layer."));
                               return;
                           }
                           // Building -> the volume's own frame: undo the manual transform and the placement.
                           const glm::dmat4 toLocal = glm::inverse(layer()->transform * document_.layerLocalToBuilding(index));
                           setPointCoordinates(row, true, glm::dvec3(toLocal * glm::dvec4(*it->layerPoint, 1.0)));
                       });
}

void RegistrationPanel::fillTable() {
    fillingTable_ = true;
    const auto& points = current().points;
    table_->setRowCount(static_cast<int>(points.size()));
    for (int r = 0; r < static_cast<int>(points.size()); ++r) {
        const ControlPoint& p = points[static_cast<std::size_t>(r)];
        const auto set = [&](int c, const QString& text, bool editable) {
            auto* item = table_->item(r, c);
            if (!item) {
                item = new QTableWidgetItem;
                table_->setItem(r, c, item);
            }
            item->setText(text);
            item->setFlags(editable ? item->flags() | Qt::ItemIsEditable : item->flags() & ~Qt::ItemIsEditable);
        };
        set(kName, QString::fromStdString(p.name), true);
        for (int a = 0; a < 3; ++a) {
            // A tenth of a millimetre on screen; an unedited cell keeps the full value.
            set(kLocalX + a, QString::number(p.local[a], 'f', 4), true);
            set(kBuildingX + a, QString::number(p.building[a], 'f', 4), true);
        }
        set(kResidual, QString(), false);
        set(kLeaveOneOut, QString(), false);
    }
    fillingTable_ = false;
}

void RegistrationPanel::estimate() {
    const Draft& d = current();
    for (int i = 0; i < model_->count(); ++i) {
        if (model_->itemData(i).toInt() == static_cast<int>(d.model)) model_->setCurrentIndex(i);
    }
    bool ok = false;
    QString text;
    try {
        const registration::RegistrationResult result = registration::registerControlPoints(d.points, d.model);
        ok = true;
        fillingTable_ = true;
        for (std::size_t r = 0; r < result.points.size() && static_cast<int>(r) < table_->rowCount(); ++r) {
            const auto& p = result.points[r];
            const int row = static_cast<int>(r);
            table_->item(row, kResidual)->setText(millimetres(p.residual));
            table_->item(row, kLeaveOneOut)->setText(millimetres(p.leaveOneOut) + (p.suspect ? tr(" suspect") : QString()));
            const QBrush brush = p.suspect ? QBrush(QColor(255, 200, 190)) : QBrush();
            for (int c = 0; c < kColumns; ++c) table_->item(row, c)->setBackground(brush);
        }
        fillingTable_ = false;
        text = tr("RMS %1, largest %2, scale %3 (%4).")
                   .arg(millimetres(result.rms), millimetres(result.maxResidual))
                   .arg(result.scale, 0, 'f', 5)
                   .arg(QString::fromUtf8(registrationModelName(d.model).data()));
        if (std::any_of(result.points.begin(), result.points.end(), [](const auto& p) { return p.suspect; })) {
            text += tr(" A point left out fits far worse than the others: probably mis-picked.");
        }
    } catch (const Error& e) {
        fillingTable_ = false;
        text = QString::fromStdString(e.what());
    }
    const VolumeLayer* l = layer();
    const bool applied = l && l->registration && l->registration->points == d.points && l->registration->model == d.model;
    if (l && l->registration) {
        const QString problem = document_.registrationError(layerIndex());
        text += problem.isEmpty() ? (applied ? tr("\nApplied: the layer is placed by these points.")
                                             : tr("\nThe layer is placed by %1 applied points; Apply replaces them.")
                                                   .arg(l->registration->points.size()))
                                  : tr("\nThe applied points place nothing: %1").arg(problem);
    } else {
        text += tr("\nThe layer is placed by its file's own transform.");
    }
    summary_->setText(text);
    apply_->setEnabled(ok && !applied);
    remove_->setEnabled(l && l->registration.has_value());
}

void RegistrationPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    Draft& d = current();
    if (!d.edited) {
        // Until the user edits, the draft is what the layer has.
        d.model = l->registration ? l->registration->model : RegistrationModel::Similarity;
        d.points = l->registration ? l->registration->points : std::vector<ControlPoint>{};
    }
    fillTable();
    estimate();
}

}  // namespace bauvox::app
