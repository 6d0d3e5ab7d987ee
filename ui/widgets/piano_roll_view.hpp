#pragma once

#include "midi/note.hpp"

#include <QColor>
#include <QRectF>
#include <QWidget>
#include <vector>

namespace duet::ui {

/// Both voices, live: a piano roll that scrolls with the music. The human's notes and the
/// partner's chords are drawn as bars on a pitch axis (a row per key, black keys shaded, C rows
/// labelled) over the last `span` seconds up to now, which sits at the right edge.
///
/// Notes are in seconds on one clock with `now`; a note whose off is not after its on is still
/// sounding and is drawn up to now. The pitch range follows the notes shown (at least two
/// octaves, centred on them).
class PianoRollView : public QWidget {
    Q_OBJECT
public:
    static inline const QColor kHumanColour{31, 119, 180};
    static inline const QColor kPartnerColour{255, 127, 14};

    explicit PianoRollView(QWidget* parent = nullptr);

    /// The notes to draw and the time at the right edge; repaints.
    void show_notes(std::vector<midi::Note> human, std::vector<midi::Note> partner, double now);
    /// Forgets the notes (a new take).
    void clear();

    /// Seconds shown across the widget.
    void set_span(double seconds);
    double span() const { return span_; }
    double now() const { return now_; }
    /// The lowest and highest key of the rows drawn.
    int lowest_key() const { return low_; }
    int highest_key() const { return high_; }

    /// Where a note is drawn in widget coordinates (empty when it lies outside the time shown).
    QRectF note_rect(const midi::Note& note) const;
    /// The notes of each voice that lie in the time shown.
    std::size_t visible_human() const { return count_visible(human_); }
    std::size_t visible_partner() const { return count_visible(partner_); }

    QSize sizeHint() const override { return {640, 220}; }
    QSize minimumSizeHint() const override { return {200, 100}; }

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    QRectF roll_area() const;
    double x_of(double time) const;
    double row_height() const;
    void fit_keys();
    std::size_t count_visible(const std::vector<midi::Note>& notes) const;

    std::vector<midi::Note> human_, partner_;
    double now_ = 0.0;
    double span_ = 10.0;
    int low_ = 48, high_ = 72;
};

} // namespace duet::ui
