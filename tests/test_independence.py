"""The numpy-only laws and references import without MuJoCo or Gymnasium, and the environment never imports the
references it is checked against.  Each check runs in a fresh interpreter, since this one has
imported everything already."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

# A meta-path finder ahead of every other one that refuses a package and its submodules, as if it were not installed.
REFUSE = textwrap.dedent(
    """
    import importlib.abc
    import sys

    class Refuse(importlib.abc.MetaPathFinder):
        def __init__(self, *names):
            self.names = set(names)

        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in self.names:
                raise ModuleNotFoundError(f"No module named {name!r} (refused by the test)", name=name)
            return None
    """
)


def run_python(code: str) -> dict:
    """Run ``code`` in a fresh interpreter; it prints one JSON object last, which is returned."""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_laws_and_references_import_without_mujoco_or_gymnasium():
    code = REFUSE + textwrap.dedent(
        """
        import importlib, json, pkgutil
        sys.meta_path.insert(0, Refuse("mujoco", "gymnasium"))
        import beamloco.laws, beamloco.references

        names = []
        for package in (beamloco.laws, beamloco.references):
            for info in pkgutil.iter_modules(package.__path__, package.__name__ + "."):
                importlib.import_module(info.name)
                names.append(info.name)
        print(json.dumps({"modules": names, "loaded": sorted(m for m in sys.modules
                                                             if m.partition(".")[0] in ("mujoco", "gymnasium"))}))
        """
    )
    out = run_python(code)
    expect = {"beamloco.laws.rft"} | {f"beamloco.references.{name}" for name in
                                      ("_common", "helix", "sand", "slither", "square", "swim", "wheel")}
    assert expect <= set(out["modules"]), out["modules"]
    assert out["loaded"] == []


def test_beam_env_is_imported_on_first_access():
    code = textwrap.dedent(
        """
        import json, sys
        import beamloco
        before = "mujoco" in sys.modules
        env_class = beamloco.BeamEnv
        from beamloco import BeamEnv, paper_gait
        import gymnasium
        env = gymnasium.make("beamloco/Slither-v0")
        print(json.dumps({"before": before, "after": "mujoco" in sys.modules, "same": BeamEnv is env_class,
                          "made": type(env.unwrapped) is BeamEnv, "gait": callable(paper_gait)}))
        """
    )
    assert run_python(code) == {"before": False, "after": True, "same": True, "made": True, "gait": True}


def test_environment_does_not_import_the_references():
    """Slither and the RFT sand, built, reset and stepped: the RFT medium takes its law from beamloco.laws, and no
    beamloco.references module is loaded."""
    code = textwrap.dedent(
        """
        import json, sys
        import beamloco, gymnasium
        for env in (gymnasium.make("beamloco/Slither-v0"), gymnasium.make("beamloco/SandSwim-v0", medium="rft")):
            env.reset(seed=0)
            env.step(env.action_space.sample())
            env.close()
        print(json.dumps({"references": sorted(m for m in sys.modules if m.startswith("beamloco.references")),
                          "law": "beamloco.laws.rft" in sys.modules}))
        """
    )
    assert run_python(code) == {"references": [], "law": True}
