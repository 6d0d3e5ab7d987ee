#pragma once
// What the window's tests share: waiting while Qt runs (the window's timers, repaints), and
// GoogleTest printing QStrings as text (not as arrays of UTF-16 code units) in failures.
#include "support/eventually.hpp"

#include <QApplication>
#include <QString>
#include <chrono>
#include <ostream>

QT_BEGIN_NAMESPACE
inline void PrintTo(const QString& text, std::ostream* out) {
    *out << '"' << text.toStdString() << '"';
}
QT_END_NAMESPACE

namespace duet::window::test {

/// Lets Qt run until `condition` holds or `limit` passes; returns whether it held. With a
/// condition that never holds it simply runs Qt for `limit`.
template <class Condition>
bool eventually_shown(Condition condition,
                      std::chrono::milliseconds limit = std::chrono::seconds(60)) {
    return duet::test::eventually(
        [&] {
            QApplication::processEvents(QEventLoop::AllEvents, 20);
            return condition();
        },
        limit);
}

} // namespace duet::window::test
