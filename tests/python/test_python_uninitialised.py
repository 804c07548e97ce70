# SPDX-License-Identifier: MIT
"""A World whose __init__ never ran (libmss.World.__new__(libmss.World), as a subclass that forgets
super().__init__ makes) holds no C world: every public method and property, found by
introspection of the class, raises TypeError naming the problem instead of crashing the
interpreter. The checks run in a child interpreter, so a crash fails the test instead of ending
the test run."""

import subprocess
import sys
import textwrap

import libmss

# Arguments that get each method past pybind11's argument check to the World itself; every other
# method is called with none. The test fails if a public name is neither callable without
# arguments nor listed here (a new method needs its row).
ARGUMENTS = {
    "__copy__": (),
    "__deepcopy__": ({},),
    "__reduce_ex__": (2,),
    "add_box": (0.0, 0.0, 0.1, 0.1),
    "add_circle": (0.0, 0.0, 0.1),
    "add_particle": (0.0, 0.0),
    "add_linked_particle": (0.0, 0.0, 0.1),
    "add_particles": ([[0.0, 0.0]],),
    "add_spring": (0, 1),
    "add_segment": (0.0, 0.0, 1.0, 0.0),
    "add_springs": ([[0, 1]],),
    "begin_drag": (0, 0.0, 0.0),
    "drag_to": (0.0, 0.0),
    "load_into": ("scene.mss",),
    "keep_contacts": (8,),
    "nail": (0,),
    "obstacle_distance": (0, 0.0, 0.0),
    "pick": (0.0, 0.0),
    "pick_obstacle": (0.0, 0.0),
    "pick_spring": (0.0, 0.0),
    "remove_obstacle": (0,),
    "remove_particle": (0,),
    "remove_spring": (0,),
    "run": (1,),
    "save": ("scene.mss",),
    "set_group": (0, 1),
    "set_history_limits": (1, 1 << 20),
    "set_obstacle": (0, "circle", [0.0, 0.0, 0.1, 0.0, 0.0]),
    "set_spring": (0,),
    "step": (1 / 60,),
    "toggle_nail": (0,),
    "unnail": (0,),
}

# Names that are not calls on a World: __setstate__ is how pickle initialises one (it must work
# on an uninitialised World), __init__ makes it, the rest are Python's or pybind11's own.
NOT_CALLS = {"__init__", "__setstate__", "__new__", "__init_subclass__", "__subclasshook__", "__class__",
             "__doc__", "__module__", "__dict__", "__weakref__", "__dir__", "__format__", "__sizeof__",
             "__getattribute__", "__setattr__", "__delattr__", "__hash__", "__eq__", "__ne__", "__lt__",
             "__le__", "__gt__", "__ge__", "__str__", "__reduce__", "_pybind11_conduit_v1_",
             "__getstate__", "__annotations__", "__static_attributes__", "__firstlineno__"}

CHILD = textwrap.dedent(
    """
    import json, sys
    import libmss
    arguments = json.loads(sys.argv[1])
    names = [n for n in dir(libmss.World) if n not in set(json.loads(sys.argv[2]))]
    checked = []
    for name in names:
        attribute = getattr(libmss.World, name)
        w = libmss.World.__new__(libmss.World)
        if isinstance(attribute, property):
            attempts = [("get", lambda: getattr(w, name))]
            if attribute.fset is not None:
                attempts.append(("set", lambda: setattr(w, name, getattr(libmss.World(), name))))
        else:
            attempts = [("call", lambda: getattr(w, name)(*arguments.get(name, [])))]
        for how, attempt in attempts:
            try:
                attempt()
            except TypeError as error:
                if "never initialised" not in str(error):
                    sys.exit(f"{name} ({how}): TypeError without the message: {error}")
            else:
                sys.exit(f"{name} ({how}) did not raise")
            checked.append(f"{name}:{how}")
    # the pickled state is the scene text, so __getstate__ must raise too; __setstate__ initialises
    w = libmss.World.__new__(libmss.World)
    try:
        w.__getstate__()
    except TypeError as error:
        assert "never initialised" in str(error)
    else:
        sys.exit("__getstate__ did not raise")
    w.__setstate__(libmss.default_scene().__getstate__())
    assert w.particle_count == 5
    print(" ".join(checked))
    """
)


def test_every_method_and_property_of_an_uninitialised_world_raises_type_error() -> None:
    import json

    done = subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps(ARGUMENTS), json.dumps(sorted(NOT_CALLS))],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, (done.returncode, done.stdout, done.stderr)
    checked = {entry.split(":")[0] for entry in done.stdout.split()}
    public = {n for n in dir(libmss.World) if n not in NOT_CALLS}
    # every public name was checked, including the properties' setters (particle_count has none)
    assert checked == public
    assert "particle_count:get" in done.stdout.split() and "restitution:set" in done.stdout.split()
