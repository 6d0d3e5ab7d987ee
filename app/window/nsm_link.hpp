#pragma once

#include "nsm/nsm_client.hpp"

#include <QObject>
#include <filesystem>
#include <memory>
#include <string>

QT_BEGIN_NAMESPACE
class QTimer;
QT_END_NAMESPACE

namespace duet::window {

class MainWindow;

/// Duet under a session manager (NSM): announces itself to the manager at `url` and lets the
/// manager open and save the window's session. The window must be built with
/// WindowOptions::session_managed (no New, Open, Save As), and must outlive the link.
///
///   /nsm/client/open PATH  keeps the session in nsm::session_file(PATH) (PATH/session.json):
///                          opens it when it exists, else opens a new session there and saves it
///                          at once; a file that does not open is ERR_BAD_PROJECT, one that
///                          cannot be created ERR_CREATE_FAILED, and nothing is changed then.
///   /nsm/client/save       saves the session to that file.
///   dirty                  follows MainWindow::dirty().
///
/// Capabilities: ":switch:dirty:message:" (the window opens another session in place). A poll
/// timer (kPollMs) runs the client on the GUI thread, so the handlers run there.
class NsmLink : public QObject {
    Q_OBJECT
public:
    static constexpr int kPollMs = 50;

    /// Throws std::runtime_error when the URL is not an NSM server's or the announce cannot be
    /// sent.
    NsmLink(MainWindow& window, const std::string& url, const std::string& executable_name);
    ~NsmLink() override;

    const nsm::Client& client() const { return *client_; }
    /// Where the manager asked the session to be kept; empty before an open.
    const std::filesystem::path& session_file() const { return file_; }

public slots:
    void poll();

private:
    nsm::Result open(const std::string& path, const std::string& display_name,
                     const std::string& client_id);
    nsm::Result save();

    MainWindow& window_;
    std::unique_ptr<nsm::Client> client_;
    std::filesystem::path file_;
    QTimer* timer_ = nullptr;
};

} // namespace duet::window
