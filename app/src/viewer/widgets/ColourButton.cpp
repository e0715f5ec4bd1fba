#include "viewer/widgets/ColourButton.hpp"

#include <QColorDialog>
#include <QPainter>
#include <QPixmap>

namespace bauvox::app {

ColourButton::ColourButton(QWidget* parent) : QToolButton(parent) {
    setIconSize(QSize(40, 16));
    connect(this, &QToolButton::clicked, this, [this] {
        const QColor picked = QColorDialog::getColor(colour_, this, tr("Choose a colour"),
                                                     alphaEditable_ ? QColorDialog::ShowAlphaChannel : QColorDialog::ColorDialogOptions());
        if (picked.isValid() && picked != colour_) {
            setColour(picked);
            emit colourPicked(picked);
        }
    });
    setColour(colour_);
}

void ColourButton::setColour(const QColor& colour) {
    colour_ = colour;
    QPixmap swatch(iconSize());
    swatch.fill(colour);
    QPainter p(&swatch);
    p.setPen(QColor(90, 90, 90));
    p.drawRect(swatch.rect().adjusted(0, 0, -1, -1));
    setIcon(QIcon(swatch));
    setToolTip(colour.alpha() < 255 ? colour.name(QColor::HexArgb) : colour.name());
}

}  // namespace bauvox::app
