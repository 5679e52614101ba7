#include "routes/job_views.hpp"

#include <cmath>

#include "porthos/common/overloaded.hpp"
#include "routes/json_views.hpp"

namespace porthos::routes {

using nlohmann::json;

namespace {

double unix_seconds(jobs::Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

json arm_execution_json(const execution::ArmExecutionOutcome& o) {
  return {{"duration", o.duration},
          {"trajectory_duration", o.trajectory_duration},
          {"goal_error", o.goal_error},
          {"goal_reached", o.goal_reached},
          {"max_tracking_error", o.max_tracking_error},
          {"rms_tracking_error", o.rms_tracking_error},
          {"contacts", o.contacts},
          {"started_at_sim_time", o.started_at}};
}

json base_execution_json(const execution::BaseExecutionOutcome& o) {
  return {{"duration", o.duration},
          {"trajectory_duration", o.trajectory_duration},
          {"final_pose", pose2d_json(o.final_pose)},
          {"position_error", o.position_error},
          {"yaw_error", o.yaw_error},
          {"max_cross_track_error", o.max_cross_track_error},
          {"rms_cross_track_error", o.rms_cross_track_error},
          {"contacts", o.contacts},
          {"started_at_sim_time", o.started_at}};
}

json task_json(const jobs::TaskReport& report) {
  json stages = json::array();
  for (const auto& s : report.stages) {
    stages.push_back({{"name", s.name},
                      {"status", std::string(to_string(s.state))},
                      {"error", s.error},
                      {"planning_time", s.planning_time},
                      {"execution_time", s.execution_time},
                      {"sim_time_start", s.sim_time_start},
                      {"sim_time_end", s.sim_time_end},
                      {"figures", s.figures}});
  }
  return {{"stages", stages},
          {"figures", report.figures},
          {"holding", report.holding ? json(*report.holding) : json(nullptr)}};
}

// A failed base plan reports what it tried.
json failed_base_plan_json(const planning::BasePlanResult& r) {
  return {{"planner", r.planner},
          {"mode", r.mode},
          {"planning_time", r.planning_time},
          {"states_sampled", r.states_sampled}};
}

json whole_body_execution_json(const jobs::WholeBodyExecutionOutcome& o) {
  json out = {{"arm", arm_execution_json(o.arm)}, {"base", base_execution_json(o.base)}};
  if (!o.error.empty()) out["error"] = o.error;
  return out;
}

json failed_whole_body_plan_json(const planning::WholeBodyPlanResult& r) {
  return {{"planner", r.planner},
          {"planning_time", r.planning_time},
          {"validity_checks", r.validity_checks}};
}

json result_json(const jobs::JobResult& result) {
  return std::visit(
      Overloaded{
          [](std::monostate) { return json(nullptr); },
          [](const std::shared_ptr<const planning::ArmPlanResult>& r) {
            return r ? arm_plan_json(*r) : json(nullptr);
          },
          [](const std::shared_ptr<const planning::BasePlanResult>& r) {
            if (!r) return json(nullptr);
            return r->success ? base_plan_json(*r) : failed_base_plan_json(*r);
          },
          [](const execution::ArmExecutionOutcome& o) { return arm_execution_json(o); },
          [](const execution::BaseExecutionOutcome& o) { return base_execution_json(o); },
          [](const std::shared_ptr<const jobs::TaskReport>& r) {
            return r ? task_json(*r) : json(nullptr);
          },
          [](const std::shared_ptr<const planning::WholeBodyPlanResult>& r) {
            if (!r) return json(nullptr);
            return r->success ? whole_body_plan_json(*r) : failed_whole_body_plan_json(*r);
          },
          [](const jobs::WholeBodyExecutionOutcome& o) { return whole_body_execution_json(o); },
      },
      result);
}

json progress_json(const jobs::JobProgress& progress) {
  return std::visit(
      Overloaded{
          [](std::monostate) { return json(nullptr); },
          [](const execution::ArmProgress& p) {
            return json{{"fraction", p.fraction}, {"tracking_error", p.tracking_error}};
          },
          [](const execution::BaseProgress& p) {
            return json{{"fraction", p.fraction},
                        {"cross_track_error", p.cross_track_error},
                        {"phase", p.phase}};
          },
          [](const jobs::TaskProgress& p) {
            return json{{"fraction", p.fraction},
                        {"stage", p.stage},
                        {"stage_index", p.stage_index},
                        {"stages", p.stages}};
          },
      },
      progress);
}

}  // namespace

json job_summary_json(const jobs::JobView& job) {
  json out = {{"id", job.id},
              {"kind", std::string(to_string(job.kind))},
              {"group", std::string(to_string(job.group))},
              {"status", std::string(to_string(job.state))},
              {"created_at", unix_seconds(job.created)}};
  if (job.started) out["started_at"] = unix_seconds(*job.started);
  if (job.ended) out["finished_at"] = unix_seconds(*job.ended);
  if (!job.error.empty()) out["error"] = job.error;
  if (auto progress = progress_json(job.progress); !progress.is_null()) out["progress"] = progress;
  return out;
}

json job_json(const jobs::JobView& job) {
  json out = job_summary_json(job);
  out["request"] = job.request ? *job.request : json::object();
  if (auto result = result_json(job.result); !result.is_null()) out["result"] = std::move(result);
  return out;
}

json trace_json(const std::string& id, const jobs::Trace& page) {
  return {{"id", id},
          {"joints", page.columns},
          {"total", page.total},
          {"offset", page.offset},
          {"dropped", page.dropped},
          {"time", page.time},
          {"desired", page.desired},
          {"actual", page.actual}};
}

json trajectory_json(const planning::Trajectory& trajectory,
                     const std::vector<std::string>& joint_names) {
  json points = json::array();
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    points.push_back({{"t", trajectory.time[k]},
                      {"positions", trajectory.positions[k]},
                      {"velocities", trajectory.velocities[k]}});
  }
  return {{"joint_names", joint_names}, {"duration", trajectory.duration()}, {"points", points}};
}

json arm_plan_json(const planning::ArmPlanResult& r) {
  json path = json::array();
  for (const auto& q : r.path) path.push_back(q);
  json out = {{"planner", r.planner},
              {"planning_time", r.planning_time},
              {"simplify_time", r.simplify_time},
              {"states_sampled", r.states_sampled},
              {"validity_checks", r.validity_checks},
              {"joint_names", r.joint_names},
              {"path", path},
              {"path_length", r.path_length},
              {"ee_path_length", r.ee_path_length},
              {"valid", r.valid},
              {"trajectory", trajectory_json(r.trajectory, r.joint_names)}};
  if (r.max_orientation_deviation > 0.0) {
    out["max_orientation_deviation"] = r.max_orientation_deviation;
  }
  if (std::isfinite(r.min_clearance)) out["min_clearance"] = r.min_clearance;
  for (const auto& [key, clearance] : {std::pair{"start_clearance", &r.start_clearance},
                                       std::pair{"goal_clearance", &r.goal_clearance}}) {
    if (!*clearance) continue;
    const auto& c = **clearance;
    out[key] = {{"distance", std::isfinite(c.distance) ? json(c.distance) : json(nullptr)},
                {"closest", c.first.empty() ? json(nullptr) : json::array({c.first, c.second})}};
  }
  if (r.planner == "cartesian") {
    out["cartesian"] = {{"fraction", r.fraction}, {"max_line_deviation", r.max_line_deviation}};
    if (r.success && !r.error.empty()) out["cartesian"]["stopped"] = r.error;
  }
  return out;
}

json base_plan_json(const planning::BasePlanResult& r) {
  json path = json::array();
  for (const auto& p : r.path) path.push_back(pose2d_json(p));
  json controls = json::array();
  for (const auto& c : r.controls) {
    controls.push_back({{"v", c.twist.v}, {"omega", c.twist.omega}, {"duration", c.duration}});
  }
  json points = json::array();
  const auto& t = r.trajectory;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    points.push_back({{"t", t.time[k]},
                      {"x", t.poses[k].x},
                      {"y", t.poses[k].y},
                      {"theta", t.poses[k].theta},
                      {"v", t.twists[k].v},
                      {"omega", t.twists[k].omega}});
  }
  return {{"planner", r.planner},
          {"mode", r.mode},
          {"planning_time", r.planning_time},
          {"simplify_time", r.simplify_time},
          {"states_sampled", r.states_sampled},
          {"validity_checks", r.validity_checks},
          {"path", path},
          {"controls", controls},
          {"path_states", r.path_states},
          {"connected", r.connected},
          {"path_length", r.path_length},
          {"path_duration", r.path_duration},
          {"goal", pose2d_json(r.goal)},
          {"goal_position_error", r.goal_position_error},
          {"goal_yaw_error", r.goal_yaw_error},
          {"bounds",
           {{"x_low", r.bounds.x_low},
            {"x_high", r.bounds.x_high},
            {"y_low", r.bounds.y_low},
            {"y_high", r.bounds.y_high}}},
          {"trajectory", {{"duration", t.duration()}, {"points", points}}}};
}

json whole_body_plan_json(const planning::WholeBodyPlanResult& r) {
  const auto configuration = [&r](const planning::WholeBodyConfiguration& c) {
    json joints = json::object();
    for (std::size_t k = 0; k < c.arm.size(); ++k) joints[r.arm_joint_names[k]] = c.arm[k];
    return json{{"pose2d", pose2d_json(c.base)}, {"joints", joints}};
  };
  json path = json::array();
  for (const auto& c : r.path) path.push_back(configuration(c));
  return {{"planner", r.planner},
          {"planning_time", r.planning_time},
          {"simplify_time", r.simplify_time},
          {"validity_checks", r.validity_checks},
          {"goal", configuration(r.goal)},
          {"path", path},
          {"base_travel", r.base_travel},
          {"base_turn", r.base_turn},
          {"arm_path_length", r.arm_path_length},
          {"ee_path_length", r.ee_path_length},
          {"valid", r.valid},
          {"duration", r.arm_trajectory.duration()},
          {"trajectory", trajectory_json(r.arm_trajectory, r.arm_joint_names)},
          {"base", base_plan_json(*r.base)}};
}

}  // namespace porthos::routes
