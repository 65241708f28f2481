"""scripts/check_includes.py (docs/architecture.md): it passes on this repository and on a tree
whose includes point down the layers, and fails, naming file, line and arrow, on an upward or
sideways include, on a cycle between areas and on an area its table does not name."""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check_includes.py"


def check(root):
    return subprocess.run([sys.executable, str(SCRIPT), str(root)], capture_output=True,
                          text=True, timeout=60)


def write(root, relative, *includes):
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("#pragma once\n" + "".join(f'#include "{i}"\n' for i in includes))


def layered_tree(root):
    """core < io < orientation < sysid < balance < sim, as the table has them."""
    write(root, "include/mova/core/error.hpp", "mova/core/other.hpp")
    write(root, "include/mova/io/reader.hpp", "mova/core/error.hpp")
    write(root, "src/orientation/ekf.cpp", "mova/io/reader.hpp", "../core/option_checks.hpp")
    write(root, "include/mova/sysid/model.hpp", "mova/core/error.hpp")
    write(root, "src/balance/torque.cpp", "mova/sysid/model.hpp", "mova/orientation/ekf.hpp")
    write(root, "include/mova/sim/balance.hpp", "mova/balance/torque.hpp")


def test_this_repository_passes():
    result = check(ROOT)
    assert result.returncode == 0, result.stderr
    assert "no cycle" in result.stdout


def test_a_layered_tree_passes(tmp_path):
    layered_tree(tmp_path)
    result = check(tmp_path)
    assert result.returncode == 0, result.stderr


def test_an_upward_include_fails_naming_file_line_and_arrow(tmp_path):
    layered_tree(tmp_path)
    # Line 3 of the file: the pragma, a legal include, then io -> sysid (sysid does not reach io,
    # so this is no cycle: the upward rule alone must catch it).
    write(tmp_path, "src/io/csv_reader.cpp", "mova/io/reader.hpp", "mova/sysid/model.hpp")
    result = check(tmp_path)
    assert result.returncode == 1
    assert "src/io/csv_reader.cpp:3: upward include io -> sysid" in result.stderr
    assert "cycle" not in result.stderr


def test_a_relative_include_into_a_higher_area_fails(tmp_path):
    layered_tree(tmp_path)
    write(tmp_path, "src/core/frames.cpp", "../io/text_table.hpp")
    result = check(tmp_path)
    assert result.returncode == 1
    assert "src/core/frames.cpp:2: upward include core -> io" in result.stderr


def test_a_sideways_include_fails(tmp_path):
    layered_tree(tmp_path)
    write(tmp_path, "include/mova/joint/joint_centre.hpp", "mova/sysid/model.hpp")
    result = check(tmp_path)
    assert result.returncode == 1
    assert "include/mova/joint/joint_centre.hpp:2: sideways (same level) include joint -> sysid" \
        in result.stderr


def test_a_cycle_fails_and_names_each_arrow(tmp_path):
    layered_tree(tmp_path)
    # control -> biomech -> control, the cycle main had before issue 18.
    write(tmp_path, "include/mova/biomech/pendulum.hpp", "mova/control/lti.hpp")
    write(tmp_path, "include/mova/control/neuromuscular.hpp", "mova/biomech/pendulum.hpp")
    result = check(tmp_path)
    assert result.returncode == 1
    assert ("cycle between areas: biomech -> control (include/mova/biomech/pendulum.hpp:2), "
            "control -> biomech (include/mova/control/neuromuscular.hpp:2)") in result.stderr
    assert "include/mova/control/neuromuscular.hpp:2: upward include control -> biomech" \
        in result.stderr


def test_an_area_missing_from_the_table_fails(tmp_path):
    layered_tree(tmp_path)
    write(tmp_path, "include/mova/report/html.hpp", "mova/core/error.hpp")
    result = check(tmp_path)
    assert result.returncode == 1
    assert "area 'report' is not in the layering table" in result.stderr
