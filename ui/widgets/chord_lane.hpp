#pragma once

#include "widgets/control_surface.hpp"

#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

QT_BEGIN_NAMESPACE
class QLabel;
QT_END_NAMESPACE

namespace duet::ui {

/// What the chord lane shows: the accompanist's output controls.
struct ChordLaneValues {
    float chord = -1.0f;        ///< the current bar's chord class (0 C … 6 Bdim), -1 none
    float next_chord = -1.0f;   ///< the chord decided (or guessed) for the next bar
    float ck = 0.0f;            ///< strokes of the current bar's chord (0: it rests)
    float bar = 0.0f;           ///< the human's bar, 1-based; 0 when no phrase runs
    float tracked_tempo = 0.0f; ///< BPM
};

/// One chord the accompanist weighed for a bar, and the model's probability of it.
struct ChordCandidate {
    float chord = -1.0f; ///< class index (0 C … 6 Bdim)
    float probability = 0.0f;
};

/// The accompanist at a glance: the current chord in big letters, the next one beside it, the
/// consecutive keystrokes (CK) of the bar as dots, the bar number and the tracked tempo, and a
/// lane of the chords of the last bars played. Fed from the accompanist's output controls
/// (symbols chord, next_chord, ck, bar, tracked_tempo) by refresh(), or directly by show_values().
class ChordLane : public QWidget {
    Q_OBJECT
public:
    /// Bars kept in the lane.
    static constexpr int kHistoryBars = 8;
    /// Candidates shown per decision.
    static constexpr std::size_t kCandidates = 3;

    explicit ChordLane(QWidget* parent = nullptr);

    /// The accompanist to read (its ports are looked up by symbol; a missing one reads as
    /// "none"); nullptr: show nothing. The surface must outlive the lane or be replaced first.
    void set_surface(ControlSurface* accompanist);

    /// "C", "Dm", "Em", "F", "G", "Am", "Bdim" for the class indices 0 … 6; "–" for none (-1)
    /// or anything else.
    static QString chord_name(float value);

    /// The texts shown.
    QString current_chord() const;
    QString next_chord() const;
    QString strokes() const;
    QString bar() const;
    QString tempo() const;
    /// The lane, oldest first: "bar: chord" of the last bars (at most kHistoryBars).
    QStringList history() const;
    /// The line under the chords: the last decision's bar, the chord chosen and the model's most
    /// likely candidates ("bar 5: G — the model: G 46 % · C 21 % · Em 12 %"; the chord chosen
    /// weighs the melody heard too, so it may be another); empty before the first.
    QString candidates() const;

public slots:
    /// Reads the surface's outputs and shows them.
    void refresh();
    /// Shows `values`. A new bar number enters the lane with the chord shown for it; a bar number
    /// lower than the last starts a new phrase and clears the lane.
    void show_values(const ChordLaneValues& values);
    /// Shows the accompanist's latest decision, as it reported it: its bar, the chord chosen
    /// (-1: the bar rests) and the chords the model weighed (the kCandidates likeliest shown).
    void show_decision(int bar, float chosen, std::vector<ChordCandidate> candidates);

private:
    void show_history();

    ControlSurface* surface_ = nullptr;
    std::optional<std::uint32_t> chord_port_, next_port_, ck_port_, bar_port_, tempo_port_;
    QLabel* current_ = nullptr;
    QLabel* next_ = nullptr;
    QLabel* strokes_ = nullptr;
    QLabel* bar_ = nullptr;
    QLabel* tempo_ = nullptr;
    QLabel* candidates_ = nullptr;
    std::array<QLabel*, kHistoryBars> lane_{};
    struct Played {
        int bar = 0;
        QString chord;
    };
    std::vector<Played> played_; ///< oldest first, at most kHistoryBars
};

} // namespace duet::ui
