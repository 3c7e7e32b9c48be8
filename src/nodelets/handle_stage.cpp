// F/T input: the handle quantities (HandleStage, core::HandleModel) from ft/raw of any F/T source. The Axia80's
// own driver can run the same stage in its receive thread instead (FtDriver ~handle_stage), one hop shorter.
#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "fuzzy_walker/ros/handle_stage.h"

namespace fuzzy_walker {

class HandleStageNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    std::string why;
    if (!stage_.init(getNodeHandle(), getPrivateNodeHandle(), &why)) {
      NODELET_FATAL("handle_stage: %s; not starting (no handle input, so the controllers command zero)", why.c_str());
      return;
    }
    sub_ = getNodeHandle().subscribe("ft/raw", 50, &HandleStageNodelet::wrenchCb, this, ros::TransportHints().tcpNoDelay());
  }

  void wrenchCb(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    const auto& f = msg->wrench.force;
    const auto& t = msg->wrench.torque;
    stage_.process({f.x, f.y, f.z, t.x, t.y, t.z}, msg->header.stamp, msg->header.frame_id);
  }

  HandleStage stage_;
  ros::Subscriber sub_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::HandleStageNodelet, nodelet::Nodelet)
