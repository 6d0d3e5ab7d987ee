#include "window_app.hpp"

#include "engine/demo.hpp"
#include "headless.hpp"
#include "memory.hpp"
#include "paths/paths.hpp"
#include "window/main_window.hpp"
#include "window/nsm_link.hpp"

#include <QApplication>
#include <QIcon>
#include <QMessageBox>
#include <QPixmap>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

namespace duet::app {

namespace {

bool has_display() {
    for (const char* variable : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"})
        if (const char* v = std::getenv(variable); v != nullptr && *v != '\0')
            return true;
    return false;
}

} // namespace

int run_window(const Arguments& args, int argc, char** argv) {
    const auto screenshot = args.value("--screenshot");
    if (!has_display()) {
        if (!screenshot)
            throw UsageError("there is no display to open the window on (DISPLAY is not set): "
                             "use --headless, or set QT_QPA_PLATFORM=offscreen");
        setenv("QT_QPA_PLATFORM", "offscreen", 1); // a picture needs no display
    }
    const double seconds = args.seconds();
    lock_memory_before_the_clients();

    QApplication application(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Duet"));
    QApplication::setOrganizationName(QStringLiteral("Duet"));
    QApplication::setDesktopFileName(QStringLiteral("duet"));
    QApplication::setWindowIcon(QIcon::fromTheme(
        QStringLiteral("duet"),
        QIcon(QString::fromStdString(paths::resource_path("icons/duet.svg").string()))));

    window::WindowOptions options;
    options.rehearsal = rehearsal_options(args);
    options.rehearsal.say = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    };
    options.urdf = paths::resource_path("robot/ur5.urdf");
    const std::optional<std::string> nsm_url = nsm::Client::url_from_environment();
    options.session_managed = nsm_url.has_value();
    window::MainWindow window(options);

    QString error;
    std::unique_ptr<window::NsmLink> session_manager;
    if (nsm_url) {
        // The manager says which session to open (/nsm/client/open) and when to save.
        if (args.has("--session") || args.has("--demo"))
            throw UsageError("under a session manager (NSM_URL is set) the manager opens the "
                             "session: give no session or --demo");
        session_manager = std::make_unique<window::NsmLink>(
            window, *nsm_url, std::filesystem::path(argv[0]).filename().string());
        std::printf("session manager: %s\n", nsm_url->c_str());
    } else if (const auto file = args.value("--session")) {
        error = window.open_file(*file);
    } else if (args.has("--demo")) {
        const std::filesystem::path melody = args.value("--melody")
                                                 ? std::filesystem::path(*args.value("--melody"))
                                                 : engine::default_demo_melody();
        error = window.open_session(engine::demo_session(melody, options.rehearsal.helper_suffix));
        if (error.isEmpty() && window.transport() && window.transport()->has_player())
            window.transport()->play(1.0);
    } else {
        error = window.open_session(engine::new_session(options.rehearsal.helper_suffix));
    }
    if (!error.isEmpty()) {
        std::fprintf(stderr, "duet: %s\n", error.toLocal8Bit().constData());
        return 1;
    }
    window.show();

    if (screenshot) {
        const QString file = QString::fromStdString(*screenshot);
        int status = 0;
        QTimer::singleShot(
            static_cast<int>((seconds > 0.0 ? seconds : 3.0) * 1000.0), &window, [&] {
                if (!window.grab().save(file, "PNG")) {
                    std::fprintf(stderr, "duet: cannot write %s\n", file.toLocal8Bit().constData());
                    status = 1;
                } else {
                    std::printf("wrote %s\n", file.toLocal8Bit().constData());
                }
                window.set_unsaved_prompt(
                    [](const QString&) { return window::MainWindow::UnsavedChoice::discard; });
                window.close();
            });
        const int loop = QApplication::exec();
        return status != 0 ? status : loop;
    }
    return QApplication::exec();
}

} // namespace duet::app
