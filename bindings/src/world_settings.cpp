// libmss.World: the constructor and the parameter properties.
#include "world.hpp"

#include <limits>
#include <optional>

#include "convert.hpp"

namespace mss_py {

void init_world_settings(py::class_<World>& world) {
  const mss_world_def world_defaults = mss_default_world_def();
  world.def(py::init([](long long capacity, std::optional<long long> spring_capacity, py::object gravity,
                        py::object walls, double restitution, py::object integrator, double point_damping,
                        double spring_damping, double stiffness, double contact_epsilon, double drag_stiffness) {
              mss_world_def d = mss_default_world_def();
              const long long springs = spring_capacity ? *spring_capacity : 4 * capacity;
              const long long limit = std::numeric_limits<int32_t>::max();
              if (capacity < 0 || capacity > limit || springs < 0 || springs > limit)
                fail(MSS_ERR_BAD_VALUE, "a capacity is negative or does not fit in int32");
              d.particle_capacity = static_cast<int32_t>(capacity);
              d.spring_capacity = static_cast<int32_t>(springs);
              const auto g = to_vec2(gravity, "gravity");
              d.gravity[0] = g.first;
              d.gravity[1] = g.second;
              const auto box = to_walls(walls);
              d.has_walls = box.has_value() ? 1 : 0;
              if (box) d.walls = *box;
              d.restitution = restitution;
              d.integrator = to_integrator(integrator);
              d.point_damping = point_damping;
              d.spring_damping = spring_damping;
              d.stiffness = stiffness;
              d.contact_epsilon = contact_epsilon;
              d.drag_stiffness = drag_stiffness;
              return new World(d);
            }),
            py::arg("capacity") = 1000, py::kw_only(), py::arg("spring_capacity") = py::none(),
            py::arg("gravity") = py::make_tuple(0.0, -9.8), py::arg("walls") = py::make_tuple(-1.0, -1.0, 1.0, 1.0),
            py::arg("restitution") = 0.5, py::arg("integrator") = "semi_implicit", py::arg("point_damping") = 0.0,
            py::arg("spring_damping") = 0.0, py::arg("stiffness") = 1.0,
            py::arg("contact_epsilon") = world_defaults.contact_epsilon,
            py::arg("drag_stiffness") = world_defaults.drag_stiffness,
            R"doc(Create an empty world (mss_world_create).

capacity: particles the world can hold, fixed for its life.
spring_capacity: springs it can hold; None means 4 * capacity.
gravity: (gx, gy) in m/s^2.
walls: (xmin, ymin, xmax, ymax) in m, or None for no walls.
restitution: share of the normal speed a wall contact returns, in [0, 1].
integrator: 'semi_implicit' (alias 'modified_euler'), 'euler', 'verlet', 'implicit' or 'rk4'.
point_damping: c_p in N s/m, force -c_p v on every particle.
spring_damping: c_s in N s/m, damping along each spring.
stiffness: the global K in N; a derived spring has k = K / rest_length.
contact_epsilon: extra gap (m) kept between a particle's radius and a wall.
drag_stiffness: k (N/m) of the temporary spring a drag uses.
Raises BadValueError for a bad value, OutOfMemoryError when allocation fails.)doc");

  // -- parameters
  world
      .def_property(
          "stiffness", [](const World& W) { return W.def().stiffness; },
          [](World& W, double K) { check(mss_world_set_stiffness(W.get(), K)); },
          "The global spring constant K in N (> 0); setting it rescales every derived spring to k = K / l.")
      .def_property(
          "point_damping", [](const World& W) { return W.def().point_damping; },
          [](World& W, double c) { check(mss_world_set_point_damping(W.get(), c)); },
          "Point damping c_p in N s/m (>= 0): force -c_p v on every particle.")
      .def_property(
          "spring_damping", [](const World& W) { return W.def().spring_damping; },
          [](World& W, double c) { check(mss_world_set_spring_damping(W.get(), c)); },
          "Spring damping c_s in N s/m (>= 0): force c_s ((v_j - v_i) . u) u along each spring.")
      .def_property(
          "integrator", [](const World& W) { return std::string(integrator_name(W.def().integrator)); },
          [](World& W, py::handle name) { check(mss_world_set_integrator(W.get(), to_integrator(name))); },
          "The integrator: 'semi_implicit' (alias 'modified_euler'), 'euler', 'verlet', 'implicit' or 'rk4'.")
      .def_property(
          "walls",
          [](const World& W) -> py::object {
            const mss_world_def d = W.def();
            if (!d.has_walls) return py::none();
            return py::make_tuple(d.walls.xmin, d.walls.ymin, d.walls.xmax, d.walls.ymax);
          },
          [](World& W, py::handle value) {
            const auto box = to_walls(value);
            check(mss_world_set_walls(W.get(), box ? &*box : nullptr));
          },
          "The walls (xmin, ymin, xmax, ymax) in m, or None for no walls.")
      .def_property(
          "restitution", [](const World& W) { return W.def().restitution; },
          [](World& W, double e) { check(mss_world_set_restitution(W.get(), e)); },
          "Wall restitution in [0, 1]: the normal velocity of an impact is multiplied by -restitution.")
      .def_property(
          "gravity",
          [](const World& W) {
            const mss_world_def d = W.def();
            return py::make_tuple(d.gravity[0], d.gravity[1]);
          },
          [](World& W, py::handle value) {
            const auto g = to_vec2(value, "gravity");
            check(mss_world_set_gravity(W.get(), g.first, g.second));
          },
          "Gravity (gx, gy) in m/s^2.")
      .def_property(
          "contact_epsilon", [](const World& W) { return W.def().contact_epsilon; },
          [](World& W, double eps) { check(mss_world_set_contact_epsilon(W.get(), eps)); },
          "Extra gap in m (>= 0) kept between a particle's radius and a wall.")
      .def_property(
          "drag_stiffness", [](const World& W) { return W.def().drag_stiffness; },
          [](World& W, double k) { check(mss_world_set_drag_stiffness(W.get(), k)); },
          "Spring constant in N/m (> 0) of the temporary spring used by begin_drag.")
      .def(
          "set_energy_guard",
          [](World& W, bool on, double factor) { check(mss_world_set_energy_guard(W.get(), on ? 1 : 0, factor)); },
          py::arg("on") = true, py::arg("factor") = 10.0,
          "Turn the energy guard on or off (mss_world_set_energy_guard): when on, a step whose total energy "
          "rises above `factor` (> 1) times the start energy plus the work gravity and the drag can add "
          "raises UnstableError and is undone.");
}

}  // namespace mss_py
