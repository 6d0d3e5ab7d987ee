#include "widgets/piano_roll_view.hpp"

#include <QPainter>
#include <algorithm>
#include <cmath>

namespace duet::ui {

namespace {

constexpr double kKeyLabelWidth = 34.0;
constexpr int kMinimumKeys = 24;

bool is_black(int key) {
    switch (key % 12) {
    case 1:
    case 3:
    case 6:
    case 8:
    case 10:
        return true;
    default:
        return false;
    }
}

/// A still sounding note ends now.
double end_of(const midi::Note& note, double now) {
    return note.off > note.on ? note.off : std::max(note.on, now);
}

} // namespace

PianoRollView::PianoRollView(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void PianoRollView::show_notes(std::vector<midi::Note> human, std::vector<midi::Note> partner,
                               double now) {
    human_ = std::move(human);
    partner_ = std::move(partner);
    now_ = now;
    fit_keys();
    update();
}

void PianoRollView::clear() {
    human_.clear();
    partner_.clear();
    fit_keys();
    update();
}

void PianoRollView::set_span(double seconds) {
    span_ = std::max(1.0, seconds);
    fit_keys();
    update();
}

void PianoRollView::fit_keys() {
    int low = 127, high = 0;
    for (const auto* voice : {&human_, &partner_})
        for (const midi::Note& n : *voice)
            if (end_of(n, now_) >= now_ - span_ && n.on <= now_) {
                low = std::min<int>(low, n.pitch);
                high = std::max<int>(high, n.pitch);
            }
    if (low > high) { // nothing shown: keep the rows as they were
        return;
    }
    const int missing = kMinimumKeys - (high - low + 1);
    if (missing > 0) {
        low -= missing / 2;
        high += missing - missing / 2;
    }
    // One key of margin, within MIDI's range.
    low = std::clamp(low - 1, 0, 127 - kMinimumKeys);
    high = std::clamp(high + 1, low + kMinimumKeys, 127);
    low_ = low;
    high_ = high;
}

QRectF PianoRollView::roll_area() const {
    return QRectF(kKeyLabelWidth, 0.0, std::max(1.0, width() - kKeyLabelWidth), height());
}

double PianoRollView::x_of(double time) const {
    const QRectF area = roll_area();
    return area.right() - (now_ - time) / span_ * area.width();
}

double PianoRollView::row_height() const {
    return roll_area().height() / (high_ - low_ + 1);
}

QRectF PianoRollView::note_rect(const midi::Note& note) const {
    const double start = now_ - span_;
    const double end = end_of(note, now_);
    if (end < start || note.on > now_ || note.pitch < low_ || note.pitch > high_)
        return {};
    const QRectF area = roll_area();
    const double left = std::max(area.left(), x_of(note.on));
    const double right = std::min(area.right(), x_of(end));
    const double row = row_height();
    const double top = area.top() + (high_ - note.pitch) * row;
    return QRectF(left, top, std::max(2.0, right - left), row);
}

std::size_t PianoRollView::count_visible(const std::vector<midi::Note>& notes) const {
    return static_cast<std::size_t>(
        std::count_if(notes.begin(), notes.end(),
                      [this](const midi::Note& n) { return !note_rect(n).isNull(); }));
}

void PianoRollView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().base());
    const QRectF area = roll_area();
    const double row = row_height();
    // Key rows: black keys shaded, a line under every C, C labelled.
    QFont font = painter.font();
    font.setPointSizeF(std::max(6.0, std::min(9.0, row * 0.8)));
    painter.setFont(font);
    for (int key = low_; key <= high_; ++key) {
        const QRectF r(area.left(), area.top() + (high_ - key) * row, area.width(), row);
        if (is_black(key))
            painter.fillRect(r, palette().alternateBase());
        if (key % 12 == 0) {
            painter.setPen(palette().mid().color());
            painter.drawLine(r.bottomLeft(), r.bottomRight());
            painter.setPen(palette().text().color());
            painter.drawText(QRectF(0.0, r.top() - row, kKeyLabelWidth - 4.0, 2.0 * row),
                             Qt::AlignRight | Qt::AlignVCenter,
                             QStringLiteral("C%1").arg(key / 12 - 1));
        }
    }
    // A faint line every second.
    painter.setPen(QPen(palette().midlight().color(), 1.0, Qt::DotLine));
    for (double t = std::ceil(now_ - span_); t <= now_; t += 1.0)
        painter.drawLine(QPointF(x_of(t), area.top()), QPointF(x_of(t), area.bottom()));
    // The notes: chords underneath, the melody on top.
    painter.setRenderHint(QPainter::Antialiasing);
    for (const auto& [notes, colour] :
         {std::pair{&partner_, kPartnerColour}, std::pair{&human_, kHumanColour}}) {
        painter.setPen(colour.darker(130));
        painter.setBrush(colour);
        for (const midi::Note& n : *notes)
            if (const QRectF r = note_rect(n); !r.isNull())
                painter.drawRoundedRect(r.adjusted(0.0, 0.5, 0.0, -0.5), 2.0, 2.0);
    }
    painter.setPen(palette().text().color());
    painter.drawLine(QPointF(area.right() - 1.0, area.top()),
                     QPointF(area.right() - 1.0, area.bottom()));
}

} // namespace duet::ui
