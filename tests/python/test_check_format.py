"""scripts/check_format.sh: in a scratch git repository with this repository's .clang-format, it
passes on formatted C++ files and fails, exit 1, naming the file, on an unformatted one that is
committed since the base, changed in the working tree or untracked; a file changed before the
base is not looked at, --all looks at every file, and a bad --base is an error (exit 2)."""
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check_format.sh"
FORMATTED = "int f() { return 1; }\n"
UNFORMATTED = "int f(){return  1;}\n"

pytestmark = pytest.mark.skipif(
    shutil.which("clang-format-14") is None and shutil.which("clang-format") is None,
    reason="clang-format not installed (scripts/install-deps.sh installs clang-format-14)")


def git(repo, *args):
    env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@example.org",
               GIT_COMMITTER_NAME="t", GIT_COMMITTER_EMAIL="t@example.org")
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True, env=env)


def commit(repo, name, text):
    (repo / name).write_text(text)
    git(repo, "add", name)
    git(repo, "commit", "-q", "-m", name)


@pytest.fixture
def repo(tmp_path):
    (tmp_path / "scripts").mkdir()
    shutil.copy(SCRIPT, tmp_path / "scripts" / "check_format.sh")
    shutil.copy(ROOT / ".clang-format", tmp_path / ".clang-format")
    git(tmp_path, "init", "-q")
    commit(tmp_path, "old.cpp", UNFORMATTED)  # before the base: not checked by default
    commit(tmp_path, "a.cpp", FORMATTED)
    return tmp_path


def check(repo, *args):
    return subprocess.run([str(repo / "scripts" / "check_format.sh"), *args], cwd=repo,
                          capture_output=True, text=True, timeout=120)


def test_formatted_changes_pass_and_older_files_are_not_looked_at(repo):
    result = check(repo)
    assert result.returncode == 0, result.stderr
    assert "1 C++ files formatted" in result.stdout


def test_an_unformatted_commit_fails_naming_the_file(repo):
    commit(repo, "b.hpp", UNFORMATTED)
    result = check(repo)
    assert result.returncode == 1
    assert "b.hpp" in result.stderr and "Fix:" in result.stderr


def test_working_tree_and_untracked_files_are_checked(repo):
    (repo / "a.cpp").write_text(UNFORMATTED)
    result = check(repo)
    assert result.returncode == 1 and "a.cpp" in result.stderr
    (repo / "a.cpp").write_text(FORMATTED)
    (repo / "new.cc").write_text(UNFORMATTED)
    result = check(repo)
    assert result.returncode == 1 and "new.cc" in result.stderr


def test_all_and_base_options(repo):
    result = check(repo, "--all")
    assert result.returncode == 1 and "old.cpp" in result.stderr
    assert check(repo, "--base", "HEAD").returncode == 0  # nothing changed since HEAD
    result = check(repo, "--base", "no-such-commit")
    assert result.returncode == 2 and "not a commit" in result.stderr
