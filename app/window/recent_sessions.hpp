#pragma once

#include <QString>
#include <QStringList>

namespace duet::window {

/// The recently opened or saved session files, newest first, at most kMaximum, kept in QSettings
/// (organisation, application) under "recentSessions". Files that no longer exist are dropped
/// when the list is read.
class RecentSessions {
public:
    static constexpr int kMaximum = 8;

    RecentSessions(QString organisation, QString application);

    /// The files, newest first.
    QStringList files() const;
    /// Puts `file` (made absolute) first.
    void add(const QString& file);
    void clear();

private:
    void store(const QStringList& files) const;

    QString organisation_;
    QString application_;
};

} // namespace duet::window
