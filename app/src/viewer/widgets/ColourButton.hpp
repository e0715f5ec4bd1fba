#pragma once

#include <QColor>
#include <QToolButton>

namespace bauvox::app {

/// A button showing a colour swatch; clicking opens the colour dialog.
class ColourButton : public QToolButton {
    Q_OBJECT
public:
    explicit ColourButton(QWidget* parent = nullptr);
    /// Shows @p colour without emitting colourPicked.
    void setColour(const QColor& colour);
    QColor colour() const noexcept { return colour_; }
    /// Whether the dialog also edits the colour's alpha (off by default: opaque colours).
    void setAlphaEditable(bool editable) noexcept { alphaEditable_ = editable; }
    bool alphaEditable() const noexcept { return alphaEditable_; }

signals:
    /// The user picked a colour in the dialog.
    void colourPicked(const QColor& colour);

private:
    QColor colour_{Qt::white};
    bool alphaEditable_ = false;
};

}  // namespace bauvox::app
