#include "widgets/arm_view.hpp"

#include <QPainter>
#include <QPainterPath>
#include <QPen>
#include <algorithm>

namespace duet::ui {

namespace {

constexpr double kMargin = 8.0;     ///< pixels around each view
constexpr double kTitleRoom = 18.0; ///< pixels above each view for its title

} // namespace

ArmView::ArmView(const robot::RobotModel& model, QWidget* parent)
    : QWidget(parent), kinematics_(model) {
    setObjectName(QStringLiteral("ArmView"));
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    update_points();
}

void ArmView::set_joints(const robot::Joints& q) {
    if (q == q_)
        return;
    q_ = q;
    update_points();
    update();
}

void ArmView::update_points() {
    points_ = kinematics_.segment_points(q_);
    fingertips_ = kinematics_.fingertips(q_);
}

QRectF ArmView::side_view() const {
    const double w = width() / 2.0;
    return QRectF(kMargin, kMargin + kTitleRoom, w - 2 * kMargin,
                  height() - 2 * kMargin - kTitleRoom);
}

QRectF ArmView::top_view() const {
    return side_view().translated(width() / 2.0, 0.0);
}

double ArmView::scale() const {
    const QRectF view = side_view();
    const double reach = std::max(kinematics_.reach(), 0.1);
    return std::min(view.width(), view.height()) / (2.0 * reach * 1.05);
}

QPointF ArmView::side_point(const Eigen::Vector3d& p) const {
    const QRectF view = side_view();
    return {view.center().x() + p.x() * scale(), view.center().y() - p.z() * scale()};
}

QPointF ArmView::top_point(const Eigen::Vector3d& p) const {
    const QRectF view = top_view();
    return {view.center().x() + p.x() * scale(), view.center().y() - p.y() * scale()};
}

void ArmView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(rect(), palette().base());

    struct View {
        QRectF rect;
        QString title;
        QPointF (ArmView::*map)(const Eigen::Vector3d&) const;
    };
    const View views[] = {{side_view(), tr("Side (x–z)"), &ArmView::side_point},
                          {top_view(), tr("Top (x–y)"), &ArmView::top_point}};
    const double reach_pixels = kinematics_.reach() * scale();

    for (const View& view : views) {
        painter.setPen(QPen(palette().mid().color(), 1.0));
        painter.setBrush(Qt::NoBrush);
        painter.drawRect(view.rect);
        painter.setPen(palette().text().color());
        painter.drawText(QRectF(view.rect.left(), kMargin, view.rect.width(), kTitleRoom),
                         Qt::AlignLeft | Qt::AlignVCenter, view.title);

        // Axes through the base and the circle of full reach.
        const QPointF base = (this->*view.map)(Eigen::Vector3d::Zero());
        painter.setPen(QPen(palette().midlight().color(), 1.0, Qt::DashLine));
        painter.drawLine(QPointF(view.rect.left(), base.y()), QPointF(view.rect.right(), base.y()));
        painter.drawLine(QPointF(base.x(), view.rect.top()), QPointF(base.x(), view.rect.bottom()));
        painter.drawEllipse(base, reach_pixels, reach_pixels);

        // The links, base to hand.
        QPainterPath path;
        path.moveTo((this->*view.map)(points_.front()));
        for (std::size_t i = 1; i < points_.size(); ++i)
            path.lineTo((this->*view.map)(points_[i]));
        painter.setPen(QPen(kLinkColour, 5.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
        painter.drawPath(path);
        painter.setPen(Qt::NoPen);
        painter.setBrush(kLinkColour.lighter(160));
        for (const Eigen::Vector3d& p : points_)
            painter.drawEllipse((this->*view.map)(p), 3.0, 3.0);

        // The fingers from the hand, then the hand over them.
        const QPointF hand = (this->*view.map)(points_.back());
        painter.setPen(QPen(kFingertipColour, 2.0));
        for (const Eigen::Vector3d& tip : fingertips_)
            painter.drawLine(hand, (this->*view.map)(tip));
        painter.setPen(Qt::NoPen);
        painter.setBrush(kFingertipColour);
        for (const Eigen::Vector3d& tip : fingertips_)
            painter.drawEllipse((this->*view.map)(tip), 3.0, 3.0);
        painter.setBrush(kHandColour);
        painter.drawEllipse(hand, 5.0, 5.0);
    }
}

} // namespace duet::ui
