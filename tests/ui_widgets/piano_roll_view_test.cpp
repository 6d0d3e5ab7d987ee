// The live piano roll's geometry, worked by hand: a 434 × 208 widget keeps 34 px for the key
// labels, so the roll is 400 px wide; 10 s across at now = 20 s puts t = 10 s at x = 34 and
// t = 20 s at x = 434, 40 px a second.
#include "widgets/piano_roll_view.hpp"

#include <QImage>

#include <gtest/gtest.h>

namespace duet::ui::test {
namespace {

midi::Note note(int pitch, double on, double off) {
    midi::Note n;
    n.pitch = static_cast<std::uint8_t>(pitch);
    n.on = on;
    n.off = off;
    return n;
}

class PianoRoll : public ::testing::Test {
protected:
    PianoRoll() {
        view.resize(434, 208);
        view.set_span(10.0);
    }
    PianoRollView view;
};

TEST_F(PianoRoll, NotesLieAtTheirTimesAndKeys) {
    view.show_notes({note(60, 15.0, 17.0)}, {note(64, 12.0, 14.0)}, 20.0);
    // Keys 60..64 span 5 rows; widened to 24 around them (60 - 9 = 51 .. 64 + 10 = 74) and a key
    // of margin each side: 50 .. 75, 26 rows of 8 px.
    EXPECT_EQ(view.lowest_key(), 50);
    EXPECT_EQ(view.highest_key(), 75);
    const QRectF melody = view.note_rect(note(60, 15.0, 17.0));
    EXPECT_DOUBLE_EQ(melody.left(), 434.0 - 5.0 * 40.0);  // 234
    EXPECT_DOUBLE_EQ(melody.right(), 434.0 - 3.0 * 40.0); // 314
    EXPECT_DOUBLE_EQ(melody.top(), (75 - 60) * 8.0);      // 120
    EXPECT_DOUBLE_EQ(melody.height(), 8.0);
    EXPECT_EQ(view.visible_human(), 1u);
    EXPECT_EQ(view.visible_partner(), 1u);
}

TEST_F(PianoRoll, ASoundingNoteReachesNowAndOldNotesLeave) {
    const midi::Note sounding = note(62, 18.0, 18.0);  // no release yet
    const midi::Note old = note(62, 5.0, 9.5);         // ended before the 10 s shown
    const midi::Note straddling = note(62, 8.0, 11.0); // clipped at the left edge
    view.show_notes({sounding, old, straddling}, {}, 20.0);
    const QRectF r = view.note_rect(sounding);
    EXPECT_DOUBLE_EQ(r.left(), 434.0 - 2.0 * 40.0);
    EXPECT_DOUBLE_EQ(r.right(), 434.0);
    EXPECT_TRUE(view.note_rect(old).isNull());
    EXPECT_DOUBLE_EQ(view.note_rect(straddling).left(), 34.0);
    EXPECT_DOUBLE_EQ(view.note_rect(straddling).right(), 434.0 - 9.0 * 40.0);
    EXPECT_EQ(view.visible_human(), 2u);

    // Later it was released at 19 s. At now = 28.5 s the view shows 18.5 .. 28.5 s: its last
    // half second, clipped at the left edge; at 30 s it has left.
    const midi::Note released = note(62, 18.0, 19.0);
    view.show_notes({released}, {}, 28.5);
    EXPECT_DOUBLE_EQ(view.note_rect(released).left(), 34.0);
    EXPECT_DOUBLE_EQ(view.note_rect(released).right(), 434.0 - 9.5 * 40.0); // 54
    view.show_notes({released}, {}, 30.0);
    EXPECT_TRUE(view.note_rect(released).isNull());
    EXPECT_EQ(view.visible_human(), 0u);
}

TEST_F(PianoRoll, TheVoicesAreDrawnInTheirColours) {
    view.show_notes({note(60, 15.0, 17.0)}, {note(64, 12.0, 14.0)}, 20.0);
    const QImage image = view.grab().toImage();
    const QRectF melody = view.note_rect(note(60, 15.0, 17.0));
    const QRectF chord = view.note_rect(note(64, 12.0, 14.0));
    EXPECT_EQ(image.pixelColor(melody.center().toPoint()), PianoRollView::kHumanColour);
    EXPECT_EQ(image.pixelColor(chord.center().toPoint()), PianoRollView::kPartnerColour);
}

} // namespace
} // namespace duet::ui::test
