#include "depth_polygon_nav/planning/ompl_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <algorithm>

#include "depth_polygon_nav/planning/planner_common.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace depth_polygon_nav {

namespace {

Point2 toPoint(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return Point2(v->values[0], v->values[1]);
}

/// Exact: a motion is valid when the whole segment keeps clearance r (no sampling along it).
class SegmentMotionValidator : public ob::MotionValidator {
 public:
  SegmentMotionValidator(const ob::SpaceInformationPtr& si, const ObstacleField& field, double r)
      : ob::MotionValidator(si), field_(field), r_(r) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (!si_->isValid(s2)) {
      ++invalid_;
      return false;
    }
    const bool ok = field_.segmentFree(toPoint(s1), toPoint(s2), r_);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    if (checkMotion(s1, s2)) return true;
    // Bisection for the last free fraction of the segment.
    const Point2 a = toPoint(s1), b = toPoint(s2);
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 30; ++k) {
      const double mid = 0.5 * (lo + hi);
      (field_.segmentFree(a, a + mid * (b - a), r_) ? lo : hi) = mid;
    }
    if (last.first) si_->getStateSpace()->interpolate(s1, s2, lo, last.first);
    last.second = lo;
    return false;
  }

 private:
  const ObstacleField& field_;
  double r_;
};

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si, double range) {
  if (name == "RRTstar") {
    auto p = std::make_shared<og::RRTstar>(si);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "InformedRRTstar") {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "RRTConnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  return nullptr;
}

}  // namespace

const std::vector<std::string>& OmplPlanner::plannerNames() {
  static const std::vector<std::string> names{"RRTstar", "PRMstar", "BITstar", "InformedRRTstar", "RRTConnect"};
  return names;
}

void OmplPlanner::onInitialize(const ParameterSource& params) {
  planner_ = params.get("planner", planner_);
  simplify_ = params.get("simplify", simplify_);
  margin_ = params.get("margin", margin_);
  range_ = params.get("range", range_);
  const auto& names = plannerNames();
  if (std::find(names.begin(), names.end(), planner_) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw ParameterError("planner: unknown OMPL planner '" + planner_ + "' (known: " + known + ")");
  }
  if (!(margin_ >= 0.0)) throw ParameterError("margin must be >= 0");
  if (!(range_ >= 0.0)) throw ParameterError("range must be >= 0");
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
}

PlanResult OmplPlanner::plan(const PlanRequest& req) const {
  return planning::runPlanner(req, [&](const ObstacleField& field, planning::Clock::time_point, PlanResult& result) {
    search(req, field, result);
  });
}

void OmplPlanner::search(const PlanRequest& req, const ObstacleField& field, PlanResult& result) const {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  const double pad = margin_ + 2.0 * req.radius;
  for (int k = 0; k < 2; ++k) {
    bounds.setLow(k, field.bounds().min[k] - pad);
    bounds.setHigh(k, field.bounds().max[k] + pad);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const double r = req.radius;
  ss.setStateValidityChecker([&field, r](const ob::State* s) { return field.pointFree(toPoint(s), r); });
  const auto si = ss.getSpaceInformation();
  si->setMotionValidator(std::make_shared<SegmentMotionValidator>(si, field, r));
  ob::ScopedState<> start(space), goal(space);
  start[0] = req.start.x();
  start[1] = req.start.y();
  goal[0] = req.goal.x();
  goal[1] = req.goal.y();
  ss.setStartAndGoalStates(start, goal);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ss.setPlanner(makePlanner(planner_, si, range_));
  ss.setup();

  const ob::PlannerStatus st = ss.solve(req.time_budget);
  if (st == ob::PlannerStatus::EXACT_SOLUTION && ss.haveExactSolutionPath()) {
    if (simplify_) ss.simplifySolution(std::max(0.01, 0.1 * req.time_budget));
    const auto& states = ss.getSolutionPath().getStates();
    for (size_t k = 0; k + 1 < states.size(); ++k) result.path.addSegment(toPoint(states[k]), toPoint(states[k + 1]));
    result.status = PlanStatus::kOk;
  } else {
    result.status = PlanStatus::kTimeout;
    result.message = "no path found within the time budget (sampling cannot prove that none exists)";
  }
  result.stats["motion_checks_valid"] = static_cast<double>(si->getMotionValidator()->getValidMotionCount());
  result.stats["motion_checks_invalid"] = static_cast<double>(si->getMotionValidator()->getInvalidMotionCount());
}

}  // namespace depth_polygon_nav
