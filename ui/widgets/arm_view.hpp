#pragma once

#include "robot/kinematics.hpp"

#include <QColor>
#include <QPointF>
#include <QRectF>
#include <QWidget>
#include <vector>

namespace duet::ui {

/// The arm seen from the side and from above, drawn from its six joint angles: the links as a
/// polyline through the points of its kinematic chain (robot::Kinematics::segment_points, base to
/// hand), a dot at every joint, the hand and its
/// three fingertips. The side view is the base frame's x–z plane (z up), the top view its x–y
/// plane (y up), both centred on the base at one scale that fits the arm's full reach.
class ArmView : public QWidget {
    Q_OBJECT
public:
    /// Colours, for whoever reads the picture back.
    static inline const QColor kLinkColour{60, 60, 70};
    static inline const QColor kHandColour{214, 39, 40};
    static inline const QColor kFingertipColour{31, 119, 180};

    explicit ArmView(const robot::RobotModel& model, QWidget* parent = nullptr);

    /// Shows the arm at `q` (rad, base first); repaints only when they changed.
    void set_joints(const robot::Joints& q);
    const robot::Joints& joints() const { return q_; }
    /// The points drawn (Kinematics::segment_points at joints()) and the fingertips, base frame, m.
    const std::vector<Eigen::Vector3d>& points() const { return points_; }
    const robot::Fingertips& fingertips() const { return fingertips_; }

    /// The rectangles of the two views in widget coordinates, and where a base-frame point is
    /// drawn in each.
    QRectF side_view() const;
    QRectF top_view() const;
    QPointF side_point(const Eigen::Vector3d& p) const;
    QPointF top_point(const Eigen::Vector3d& p) const;

    QSize sizeHint() const override { return {520, 260}; }
    QSize minimumSizeHint() const override { return {240, 120}; }

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    double scale() const; ///< pixels per metre
    void update_points();

    robot::Kinematics kinematics_;
    robot::Joints q_ = robot::Joints::Zero();
    std::vector<Eigen::Vector3d> points_;
    robot::Fingertips fingertips_{};
};

} // namespace duet::ui
