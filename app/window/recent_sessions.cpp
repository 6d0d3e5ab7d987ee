#include "window/recent_sessions.hpp"

#include <QFileInfo>
#include <QSettings>

namespace duet::window {

namespace {
const QString kKey = QStringLiteral("recentSessions");
}

RecentSessions::RecentSessions(QString organisation, QString application)
    : organisation_(std::move(organisation)), application_(std::move(application)) {}

QStringList RecentSessions::files() const {
    const QSettings settings(organisation_, application_);
    QStringList kept;
    for (const QString& file : settings.value(kKey).toStringList())
        if (QFileInfo::exists(file) && !kept.contains(file))
            kept.append(file);
    return kept.mid(0, kMaximum);
}

void RecentSessions::add(const QString& file) {
    const QString absolute = QFileInfo(file).absoluteFilePath();
    QStringList list = files();
    list.removeAll(absolute);
    list.prepend(absolute);
    store(list.mid(0, kMaximum));
}

void RecentSessions::clear() {
    store({});
}

void RecentSessions::store(const QStringList& files) const {
    QSettings settings(organisation_, application_);
    settings.setValue(kKey, files);
}

} // namespace duet::window
