#include "motion/base_path_monitor.hpp"

#include <sstream>

#include <boost/asio/steady_timer.hpp>

namespace porthos::motion {

namespace {

class Monitor : public std::enable_shared_from_this<Monitor> {
 public:
  Monitor(const boost::asio::any_io_executor& executor, BasePathMonitorSetup setup)
      : timer_(executor), setup_(std::move(setup)) {}

  void schedule() {
    timer_.expires_after(setup_.period);
    timer_.async_wait([self = shared_from_this()](const boost::system::error_code& error) {
      if (error) return;
      try {
        self->check();
      } catch (const std::exception& failure) {
        // A monitor that cannot check can no longer vouch for the path: stop the base.
        self->setup_.blocked(std::string("the path monitor failed: ") + failure.what());
      }
    });
  }

 private:
  void check() {
    if (setup_.finished()) return;
    const auto scene = setup_.scene_now();
    auto options = setup_.plan->collision;
    options.padding = 0.0;  // the plan kept its margin; stop only for a real collision
    planning::BaseCollisionChecker checker(scene, options);
    // The rest of the path, then the final correction onto the goal.
    const auto& plan = *setup_.plan;
    if (blocked(checker, plan.dense, setup_.path_index->load(), "the path") ||
        blocked(checker, plan.closing, 0, "the final correction onto the goal")) {
      return;
    }
    schedule();
  }

  bool blocked(planning::BaseCollisionChecker& checker, const std::vector<planning::Pose2D>& poses,
               std::size_t from, const char* what) {
    const auto bad = planning::first_invalid_pose(checker, poses, from);
    if (!bad) return false;
    const auto& p = poses[*bad];
    std::ostringstream why;
    why << what << " became blocked at (" << p.x << ", " << p.y << ")";
    const auto contacts = checker.contacts(p);
    for (std::size_t k = 0; k < contacts.size(); ++k) why << (k ? ", " : " by ") << contacts[k];
    setup_.blocked(why.str());
    return true;
  }

  boost::asio::steady_timer timer_;
  BasePathMonitorSetup setup_;
};

}  // namespace

void start_base_path_monitor(const boost::asio::any_io_executor& executor,
                             BasePathMonitorSetup setup) {
  std::make_shared<Monitor>(executor, std::move(setup))->schedule();
}

}  // namespace porthos::motion
