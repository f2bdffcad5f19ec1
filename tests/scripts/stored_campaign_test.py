"""scripts/stored-campaign on a made-up data folder: each scale's mean and 95 % t interval against
the closed form, a single pile said as one, the S* rule (each mean inside the other's interval, up
to 1.0), the picture, a stored study and --this labelled."""
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "stored-campaign")


def pile(data, scale, seed, internal, external, seconds=1800):
    d = os.path.join(data, "scale-series", f"scale{scale}", f"seed{seed}")
    os.makedirs(d)
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump({"scale": scale, "internal_angle_deg": internal, "external_angle_deg": external, "internal_angle_se_deg": 0.6,
                   "external_angle_se_deg": 0.4, "particles": 1000, "wall_seconds": seconds, "failed": False}, f)


def study(path, scale):
    os.makedirs(os.path.dirname(path))
    est = lambda m, ci: {"mean": m, "ci95": ci, "n": 3, "of": 3}
    with open(path, "w") as f:
        json.dump({"scale": scale, "verdict": "N = 9 matches.", "rows": [
            {"spheres": 9, "internal": est(41.0, 1.5), "external": est(45.0, 2.0), "wall_seconds": 5400}]}, f)


def run(*args):
    r = subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


with tempfile.TemporaryDirectory() as data:
    for k, (i, e) in enumerate([(39, 30), (40, 32), (41, 34)], 1):
        pile(data, 0.5, k, i, e)
    pile(data, 1.0, 1, 42, 35)
    out = run(data)
    # mean 40, sd 1 -> 4.303 / sqrt(3) = 2.48; mean 32, sd 2 -> 4.97
    assert "scale 0.5 (100 × 100 × 17.0 mm, 3 piles" in out, out
    assert "internal 40.0 ± 2.5°, external 32.0 ± 5.0°" in out, out
    assert "1.5 h of piles" in out, out
    assert "internal 42.0° (one pile, ± 0.6 its slope fits' standard error)" in out, out
    assert "S*) is not decided: the series has 1 of 2 piles at scale 1.0" in out, out
    assert "no sphere-count study is stored" in out and "quick answer" not in out, out
    study(os.path.join(data, "study-scale1.0", "study.json"), 1.0)
    this = os.path.join(data, "this", "study.json")
    study(this, 0.4)
    out = run("--this", this, data)
    assert out.startswith("this run (the quick answer): scale 0.4 (80 × 80 × 13.6 mm), N = 9, 3 piles, 1.5 h of piles"), out
    assert "stored study study-scale1.0 (the answer that decides): scale 1 (200 × 200 × 34.0 mm)" in out, out
    assert "N =  9: internal 41.0 ± 1.5°, external 45.0 ± 2.0° (3 of 3 piles with an angle)" in out, out
    # a kept study without its report yet: each count's finished piles and those under way
    for k, (i, e) in enumerate([(40, 31), (42, 33)], 1):
        d = os.path.join(data, "study-scale0.5", "N28", f"pile{k}")
        os.makedirs(d)
        with open(os.path.join(d, "result.json"), "w") as f:
            json.dump({"internal_angle_deg": i, "external_angle_deg": e, "wall_seconds": 1800, "failed": False}, f)
    os.makedirs(os.path.join(data, "study-scale0.5", "N28", "pile3", "resume"))
    out = run(data)
    # mean 41, sd 1.414 -> 12.706 * 1.414 / sqrt(2) = 12.7
    assert "study study-scale0.5 under way, no verdict yet:" in out, out
    assert "N = 28: 2 piles finished, internal 41.0 ± 12.7°, external 32.0 ± 12.7°, 1.0 h of piles; 1 under way" in out, out
    assert "no sphere-count study at a box that measures the seed has reached" not in out, out  # study-scale1.0 has its verdict
    r = subprocess.run([sys.executable, script, os.path.join(data, "missing")], capture_output=True, text=True)
    assert r.returncode != 0 and "no folder" in r.stderr, r.stderr

# S*: 1.0 at 40 ± 2.48 / 32 ± 4.97 (piles 39, 40, 41 and 30, 32, 34).
with tempfile.TemporaryDirectory() as data:
    for scale, internals in ((1.0, (39, 40, 41)), (0.85, (38.5, 39.5, 40.5)), (0.7, (39.5, 41, 42.5)), (0.5, (33, 34, 35))):
        for k, i in enumerate(internals, 1):
            pile(data, scale, k, i, 30 + 2 * (k - 1))
    out = run(data)
    # 0.85: 39.5 ± 2.48 (1.0's 40 inside, and 39.5 inside 1.0's); 0.7: 41 ± 3.73 (margin 2.48 - 1); 0.5: 34 ± 2.48 is 6° off
    assert "S* = 0.7 (140 × 140 × 23.8 mm): both angles agree both ways with scale 1.0's from there up "
    "(at S*, against 1.0: internal +1.0°, external +0.0°; the thinnest margin 1.48°, the internal angle at 0.7)" in out, out
    svg = os.path.join(data, "scale.svg")
    out = run("--svg", svg, data)
    root = ET.parse(svg).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    assert len(root.findall(f"{ns}circle")) == 2 * 12, out  # both angles of every pile
    assert any(t.text == "S* = 0.7" for t in root.iter(f"{ns}text")), out
    assert any((t.text or "").startswith("internal 41.1° measured") for t in root.iter(f"{ns}text"))
    # a scale 0.85 off by more than 1.0's interval: no scale below 1.0 agrees
    for k, i in enumerate((45, 46, 47), 1):
        os.remove(os.path.join(data, "scale-series", "scale0.85", f"seed{k}", "result.json"))
        os.rmdir(os.path.join(data, "scale-series", "scale0.85", f"seed{k}"))
        pile(data, 0.85, k, i, 30)
    out = run(data)
    assert "S* = 1.0: no smaller scale's angles agree" in out, out
print("ok")
