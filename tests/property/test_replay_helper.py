import json
import subprocess
import sys

from graphsim.testing.specs import main, replay_command


def test_replay_command_rebuilds_the_spec(capsys):
    spec = {"seed": 1, "until": 0.5, "max_samples": 5, "multi_threaded": [False, True],
            "publishers": [{"node": 0, "topic": 0, "period": 0.01, "burst": 2, "depth": 3, "reliability": "reliable",
                            "durability": "transient_local", "start": 0.0}],
            "subscriptions": [{"node": 1, "topic": 0, "depth": 2, "history": "keep_all", "reliability": "reliable",
                               "durability": "transient_local", "cost": 0.02, "join": 0.15}],
            "links": [{"topic": 0, "latency": 0.001, "jitter": 0.005, "loss": 0.2}]}
    assert main([json.dumps(spec)]) == 0
    assert "0 violations" in capsys.readouterr().out
    cmd = replay_command(spec)
    assert cmd.startswith("python -m graphsim.testing.specs '")
    p = subprocess.run([sys.executable, "-m", "graphsim.testing.specs", json.dumps(spec)],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "0 violations" in p.stdout
