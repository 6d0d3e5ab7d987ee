#include "widgets/chord_lane.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "music/chord.hpp"

#include <QFont>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace duet::ui {

namespace {

// The accompanist's output symbols (its vocabulary).
constexpr const char* kChord = plugins::accompanist::symbols::chord;
constexpr const char* kNextChord = plugins::accompanist::symbols::next_chord;
constexpr const char* kCk = plugins::accompanist::symbols::ck;
constexpr const char* kBar = plugins::accompanist::symbols::bar;
constexpr const char* kTrackedTempo = plugins::accompanist::symbols::tracked_tempo;

std::optional<std::uint32_t> index_of(const ControlSurface& surface, const char* symbol) {
    const ControlPort* port = surface.find(symbol);
    if (port == nullptr)
        return std::nullopt;
    return port->index;
}

QLabel* big_label(QWidget* parent, int pixels, bool bold) {
    auto* label = new QLabel(parent);
    QFont font = label->font();
    font.setPixelSize(pixels);
    font.setBold(bold);
    label->setFont(font);
    label->setAlignment(Qt::AlignCenter);
    return label;
}

} // namespace

ChordLane::ChordLane(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("ChordLane"));
    auto* column = new QVBoxLayout(this);

    auto* top = new QGridLayout;
    current_ = big_label(this, 56, true);
    current_->setObjectName(QStringLiteral("chord"));
    next_ = big_label(this, 28, false);
    next_->setObjectName(QStringLiteral("next_chord"));
    strokes_ = big_label(this, 20, false);
    strokes_->setObjectName(QStringLiteral("ck"));
    bar_ = big_label(this, 20, false);
    bar_->setObjectName(QStringLiteral("bar"));
    tempo_ = big_label(this, 20, false);
    tempo_->setObjectName(QStringLiteral("tracked_tempo"));
    auto* now_title = new QLabel(tr("Now"), this);
    auto* next_title = new QLabel(tr("Next"), this);
    now_title->setAlignment(Qt::AlignCenter);
    next_title->setAlignment(Qt::AlignCenter);
    top->addWidget(now_title, 0, 0);
    top->addWidget(next_title, 0, 1);
    top->addWidget(current_, 1, 0, 2, 1);
    top->addWidget(next_, 1, 1);
    top->addWidget(strokes_, 2, 1);
    top->addWidget(bar_, 0, 2, 2, 1);
    top->addWidget(tempo_, 2, 2);
    top->setColumnStretch(0, 2);
    top->setColumnStretch(1, 1);
    top->setColumnStretch(2, 1);
    column->addLayout(top);

    auto* lane = new QHBoxLayout;
    for (QLabel*& cell : lane_) {
        cell = new QLabel(this);
        cell->setAlignment(Qt::AlignCenter);
        cell->setFrameShape(QFrame::StyledPanel);
        cell->setMinimumWidth(48);
        lane->addWidget(cell);
    }
    column->addLayout(lane);
    candidates_ = new QLabel(this);
    candidates_->setObjectName(QStringLiteral("candidates"));
    candidates_->setAlignment(Qt::AlignCenter);
    candidates_->setToolTip(tr("The chords the model weighed for the bar last decided"));
    column->addWidget(candidates_);
    show_values(ChordLaneValues{});
}

void ChordLane::show_decision(int bar, float chosen, std::vector<ChordCandidate> candidates) {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const ChordCandidate& a, const ChordCandidate& b) {
                         return a.probability > b.probability;
                     });
    if (candidates.size() > kCandidates)
        candidates.resize(kCandidates);
    QStringList parts;
    for (const ChordCandidate& c : candidates)
        parts << QStringLiteral("%1 %2 %")
                     .arg(chord_name(c.chord))
                     .arg(std::lround(100.0 * double(c.probability)));
    if (chosen < 0.0f)
        candidates_->setText(tr("bar %1: rests").arg(bar));
    else
        candidates_->setText(
            tr("bar %1: %2 — the model: %3").arg(bar).arg(chord_name(chosen), parts.join(" · ")));
}

QString ChordLane::candidates() const {
    return candidates_->text();
}

void ChordLane::set_surface(ControlSurface* accompanist) {
    surface_ = accompanist;
    candidates_->clear();
    chord_port_ = next_port_ = ck_port_ = bar_port_ = tempo_port_ = std::nullopt;
    played_.clear();
    if (surface_ != nullptr) {
        chord_port_ = index_of(*surface_, kChord);
        next_port_ = index_of(*surface_, kNextChord);
        ck_port_ = index_of(*surface_, kCk);
        bar_port_ = index_of(*surface_, kBar);
        tempo_port_ = index_of(*surface_, kTrackedTempo);
    }
    refresh();
}

QString ChordLane::chord_name(float value) {
    if (!std::isfinite(value))
        return QStringLiteral("–");
    const long i = std::lround(value);
    if (i < 0 || i >= music::kChordCount || std::fabs(value - float(i)) > 0.25f)
        return QStringLiteral("–");
    const std::string_view name = music::name(music::kAllChords[std::size_t(i)]);
    return QString::fromLatin1(name.data(), qsizetype(name.size()));
}

void ChordLane::refresh() {
    ChordLaneValues values;
    if (surface_ != nullptr) {
        const auto read = [this](const std::optional<std::uint32_t>& port, float otherwise) {
            return port ? surface_->control(*port) : otherwise;
        };
        values.chord = read(chord_port_, -1.0f);
        values.next_chord = read(next_port_, -1.0f);
        values.ck = read(ck_port_, 0.0f);
        values.bar = read(bar_port_, 0.0f);
        values.tracked_tempo = read(tempo_port_, 0.0f);
    }
    show_values(values);
}

void ChordLane::show_values(const ChordLaneValues& values) {
    const QString chord = chord_name(values.chord);
    current_->setText(chord);
    next_->setText(chord_name(values.next_chord));

    const long ck = std::isfinite(values.ck) ? std::clamp(std::lround(values.ck), 0L, 16L) : 0;
    if (ck <= 0)
        strokes_->setText(tr("rest"));
    else
        strokes_->setText(QStringLiteral("CK %1  %2").arg(ck).arg(QString(int(ck), QChar(0x25CF))));

    const long bar = std::isfinite(values.bar) ? std::lround(values.bar) : 0;
    bar_->setText(bar > 0 ? tr("Bar %1").arg(bar) : tr("Bar –"));
    tempo_->setText(std::isfinite(values.tracked_tempo) && values.tracked_tempo > 0.0f
                        ? tr("%1 BPM").arg(double(values.tracked_tempo), 0, 'f', 1)
                        : tr("– BPM"));

    if (bar > 0) {
        if (!played_.empty() && bar < played_.back().bar)
            played_.clear(); // a new phrase
        if (played_.empty() || bar > played_.back().bar) {
            played_.push_back(Played{int(bar), chord});
            if (played_.size() > std::size_t(kHistoryBars))
                played_.erase(played_.begin());
        } else {
            played_.back().chord = chord; // the chord may follow its bar line by a period
        }
    }
    show_history();
}

void ChordLane::show_history() {
    for (std::size_t i = 0; i < lane_.size(); ++i) {
        if (i < played_.size())
            lane_[i]->setText(QStringLiteral("%1\n%2").arg(played_[i].bar).arg(played_[i].chord));
        else
            lane_[i]->clear();
    }
}

QString ChordLane::current_chord() const {
    return current_->text();
}
QString ChordLane::next_chord() const {
    return next_->text();
}
QString ChordLane::strokes() const {
    return strokes_->text();
}
QString ChordLane::bar() const {
    return bar_->text();
}
QString ChordLane::tempo() const {
    return tempo_->text();
}

QStringList ChordLane::history() const {
    QStringList lines;
    for (const Played& p : played_)
        lines << QStringLiteral("%1: %2").arg(p.bar).arg(p.chord);
    return lines;
}

} // namespace duet::ui
