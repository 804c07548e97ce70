// SPDX-License-Identifier: MIT
// libmss.World: removing particles and springs (the index rule of mss.h,
// "Removing"), and libmss.ParticleRemoval, the result of remove_particle.
#include "world.hpp"

#include <cstdint>

#include "convert.hpp"

namespace mss_py {

namespace {

// libmss.ParticleRemoval (a collections.namedtuple), made at import and kept
// for the process like the exception classes.
PyObject* g_particle_removal = nullptr;

// A map for `count` items before a removal, which the C call fills in.
using IndexMap = py::array_t<int32_t, py::array::c_style>;

}  // namespace

void init_world_remove(py::module_& m, py::class_<World>& world) {
  py::object removal = py::module_::import("collections")
                           .attr("namedtuple")("ParticleRemoval", py::make_tuple("particle_map", "spring_map"));
  removal.attr("__module__") = "libmss";
  removal.attr("__doc__") =
      "What World.remove_particle moved: particle_map and spring_map, numpy int32 arrays as long as the counts "
      "before the call, holding each old index's new index, or -1 for a removed item.";
  m.add_object("ParticleRemoval", removal);  // add_object takes its own reference
  g_particle_removal = removal.release().ptr();

  world.def(
      "remove_particle",
      [](World& W, Integer i) {
        const auto turn = W.writing("remove_particle");
        const int32_t n = W.particles(), springs = W.springs();
        IndexMap particle_map(n), spring_map(springs);
        check(mss_world_remove_particle(W.get(), to_index(i), particle_map.mutable_data(), n,
                                              spring_map.mutable_data(), springs));
        return RemovalResult(py::reinterpret_borrow<py::object>(g_particle_removal)(particle_map, spring_map));
      },
      py::arg("i"),
      R"doc(Remove particle i and every spring attached to it, as one edit (mss_world_remove_particle).

What stays keeps its order: particles above i move down by one, each kept
spring moves down by the number of removed springs before it and its ends
follow their particles. Returns a ParticleRemoval (particle_map, spring_map):
int32 arrays, one row per index before the call, holding the new index or -1.
undo() brings the scene back bit for bit. Raises BadIndexError (naming i and
the count), StateError (while dragging: the anchor cannot be removed).)doc");

  world.def(
      "remove_spring",
      [](World& W, Integer j) {
        const auto turn = W.writing("remove_spring");
        const int32_t springs = W.springs();
        IndexMap spring_map(springs);
        check(mss_world_remove_spring(W.get(), to_index(j), spring_map.mutable_data(), springs));
        return spring_map;
      },
      py::arg("j"),
      R"doc(Remove spring j, as one edit (mss_world_remove_spring); springs above j move
down by one, particles stay. Returns spring_map: an int32 array, one row per
spring before the call, holding the new index or -1. Raises BadIndexError
(naming j and the count), StateError (while dragging).)doc");
}

}  // namespace mss_py
