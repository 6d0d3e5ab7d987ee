#include "window/nsm_link.hpp"

#include "engine/demo.hpp"
#include "nsm/session_file.hpp"
#include "window/main_window.hpp"

#include <QTimer>
#include <system_error>

namespace duet::window {

NsmLink::NsmLink(MainWindow& window, const std::string& url, const std::string& executable_name)
    : window_(window) {
    nsm::AnnounceInfo info;
    info.application_name = "Duet";
    info.capabilities = ":switch:dirty:message:";
    info.executable_name = executable_name;
    nsm::Handlers handlers;
    handlers.open = [this](const std::string& path, const std::string& display_name,
                           const std::string& client_id) {
        return open(path, display_name, client_id);
    };
    handlers.save = [this] { return save(); };
    client_ = std::make_unique<nsm::Client>(url, info, std::move(handlers));
    timer_ = new QTimer(this);
    timer_->setInterval(kPollMs);
    connect(timer_, &QTimer::timeout, this, &NsmLink::poll);
    timer_->start();
}

NsmLink::~NsmLink() = default;

void NsmLink::poll() {
    client_->poll();
    client_->set_dirty(window_.dirty());
}

nsm::Result NsmLink::open(const std::string& path, const std::string& display_name,
                          const std::string&) {
    const std::filesystem::path file = nsm::session_file(path);
    std::error_code error;
    if (std::filesystem::exists(file, error)) {
        if (const QString problem = window_.open_file(file); !problem.isEmpty())
            return nsm::Result::failure(problem.toStdString(), nsm::ErrorCode::bad_project);
    } else {
        std::filesystem::create_directories(file.parent_path(), error);
        if (error)
            return nsm::Result::failure("cannot create " + file.parent_path().string() + ": " +
                                            error.message(),
                                        nsm::ErrorCode::create_failed);
        if (const QString problem = window_.open_session(
                engine::new_session(window_.options().rehearsal.helper_suffix));
            !problem.isEmpty())
            return nsm::Result::failure(problem.toStdString(), nsm::ErrorCode::create_failed);
        if (const QString problem = window_.save_to(file); !problem.isEmpty())
            return nsm::Result::failure(problem.toStdString(), nsm::ErrorCode::create_failed);
    }
    file_ = file;
    window_.setWindowTitle(QString::fromStdString(display_name) + QStringLiteral(" — Duet"));
    return nsm::Result::success();
}

nsm::Result NsmLink::save() {
    if (file_.empty())
        return nsm::Result::failure("no session is open", nsm::ErrorCode::no_session_open);
    if (const QString problem = window_.save_to(file_); !problem.isEmpty())
        return nsm::Result::failure(problem.toStdString());
    return nsm::Result::success();
}

} // namespace duet::window
