# Qt widgets and plot code (duet_ui); depends on core/ and Qt only.

# duet_ui_plots: static images, usable offscreen (e.g. by duet-cli) and by the GUI. The confusion
# matrix is drawn with QPainter (needs a QGuiApplication); the take plots are Qt Charts (need a
# QApplication, since charts are graphics widgets).
add_library(duet_ui_plots STATIC
    plots/box_statistics.cpp
    plots/chart_image.cpp
    plots/confusion_matrix_plot.cpp
    plots/deviation_box_plot.cpp
    plots/piano_roll_plot.cpp
    plots/plot_style.cpp
    plots/robot_plots.cpp
    plots/sae_plot.cpp
    plots/time_gap_plot.cpp)
duet_unity_build(duet_ui_plots)
target_include_directories(duet_ui_plots PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(duet_ui_plots PUBLIC duet_core Qt6::Gui Qt6::Widgets Qt6::Charts
                      PRIVATE duet_warnings)

# duet_ui_widgets: the rehearsal window's widgets, over the ControlSurface interface.
add_subdirectory(widgets)
