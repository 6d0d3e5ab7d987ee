// Forward kinematics of the URDF's chain against the UR5's DH formulas.
#include "robot/kinematics.hpp"
#include "ur5.hpp"

#include <random>

#include <gtest/gtest.h>

namespace duet::robot {
namespace {

Joints joints(double a, double b, double c, double d, double e, double f) {
    Joints q;
    q << a, b, c, d, e, f;
    return q;
}

TEST(ForwardKinematics, ZeroPoseIsTheUr5sKnownFlangePosition) {
    Kinematics k(test::load_ur5("tool0"));
    const Pose flange = k.hand(Joints::Zero());
    // Worked by hand from the DH table: x = a2 + a3, y = −(d4 + d6), z = d1 − d5; the flange's
    // z axis points along −y of the base.
    EXPECT_NEAR(flange.translation().x(), -0.81725, 1e-12);
    EXPECT_NEAR(flange.translation().y(), -0.19145, 1e-12);
    EXPECT_NEAR(flange.translation().z(), -0.005491, 1e-12);
    EXPECT_TRUE(flange.linear().col(2).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
    EXPECT_TRUE(flange.linear().col(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
}

TEST(ForwardKinematics, FlangeMatchesTheDhTableAtSeveralPoses) {
    Kinematics k(test::load_ur5("tool0"));
    const Joints poses[] = {
        joints(0, 0, 0, 0, 0, 0),
        joints(0.5, -1.2, 1.4, -0.3, 0.8, -2.0),
        joints(-3.0, -0.2, -2.9, 2.5, -1.7, 6.0),
        joints(6.2, -6.2, 3.1, -6.0, 4.0, -5.5),
        test::hands_down_pose(),
    };
    for (const Joints& q : poses) {
        const Eigen::Matrix4d expected = test::ur5_dh_flange(q);
        const Eigen::Matrix4d got = k.hand(q).matrix();
        EXPECT_TRUE(got.isApprox(expected, 1e-12)) << "q = " << q.transpose() << "\n"
                                                   << got << "\nexpected\n"
                                                   << expected;
    }
}

TEST(ForwardKinematics, RandomPosesMatchTheDhTable) {
    Kinematics k(test::load_ur5("tool0"));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(-6.2, 6.2);
    for (int n = 0; n < 200; ++n) {
        Joints q;
        for (int i = 0; i < 6; ++i)
            q(i) = angle(rng);
        const Eigen::Matrix4d diff = k.hand(q).matrix() - test::ur5_dh_flange(q);
        EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-12) << q.transpose();
    }
}

TEST(ForwardKinematics, HandAndFingertipsHangFromTheFlange) {
    Kinematics hand(test::load_ur5());
    const Joints q = joints(0.3, -1.1, 1.2, -1.6, -1.5, 0.4);
    const Eigen::Matrix4d flange = test::ur5_dh_flange(q);
    const Eigen::Matrix3d r = flange.topLeftCorner<3, 3>();
    const Eigen::Vector3d p = flange.topRightCorner<3, 1>();
    EXPECT_TRUE(hand.hand(q).translation().isApprox(p + r * Eigen::Vector3d(0, 0, 0.03), 1e-12));
    const Fingertips tips = hand.fingertips(q);
    const Eigen::Vector3d little = p + r * Eigen::Vector3d(-0.047, 0, 0.13);
    const Eigen::Vector3d middle = p + r * Eigen::Vector3d(0, 0, 0.13);
    const Eigen::Vector3d thumb = p + r * Eigen::Vector3d(0.047, 0, 0.13);
    EXPECT_TRUE(tips[0].isApprox(little, 1e-12));
    EXPECT_TRUE(tips[1].isApprox(middle, 1e-12));
    EXPECT_TRUE(tips[2].isApprox(thumb, 1e-12));
    EXPECT_TRUE(hand.fingertip(q, Finger::Thumb).translation().isApprox(thumb, 1e-12));
}

TEST(ForwardKinematics, HandsDownPosePointsTheFingersAtTheFloor) {
    Kinematics k(test::load_ur5());
    const Pose h = k.hand(test::hands_down_pose());
    EXPECT_LT(h.linear().col(2).z(), -0.999);
}

// The points a window draws the arm through: the base origin, each segment's tip, the hand last,
// where the chain puts it, and none beyond the stretched chain's reach. At the zero pose the arm
// lies straight along −x (the DH table's a2 + a3 = 0.81725 m), so its reach is at least that.
TEST(ForwardKinematics, TheDrawnChainEndsAtTheHandAndStaysWithinReach) {
    Kinematics k(test::load_ur5("tool0"));
    EXPECT_GT(k.reach(), 0.81725);
    for (const Joints& q : {Joints(Joints::Zero()), joints(0.7, -1.2, 1.4, -2.0, 0.9, -0.5),
                            test::hands_down_pose()}) {
        const std::vector<Eigen::Vector3d> points = k.segment_points(q);
        ASSERT_GE(points.size(), 7u); // the base and at least the six joints' segments
        EXPECT_TRUE(points.front().isZero());
        EXPECT_LT((points.back() - k.hand(q).translation()).norm(), 1e-12);
        for (const Eigen::Vector3d& p : points)
            EXPECT_LE(p.norm(), k.reach() + 1e-9);
    }
}

} // namespace
} // namespace duet::robot
