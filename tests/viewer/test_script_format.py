# SPDX-License-Identifier: MIT
"""The script format (docs/viewer.md): errors are reported with the line
before anything runs, and paths land inside --out-dir."""


def test_unknown_command_fails_with_its_line_number(run_viewer):
    run = run_viewer("wait 1\nfrobnicate 3\n", expect_rc=1)
    assert "script.txt:2: unknown command 'frobnicate'" in run.proc.stderr


def test_unknown_key_name_fails(run_viewer):
    run = run_viewer("key NotAKey\n", expect_rc=1)
    assert "unknown key name" in run.proc.stderr


def test_bad_numbers_fail(run_viewer):
    assert "needs one whole number" in run_viewer("wait -3\n", expect_rc=1).proc.stderr
    assert "usage: click" in run_viewer("click 1\n", expect_rc=1).proc.stderr
    assert "usage: resize" in run_viewer("resize 5 5\n", expect_rc=1).proc.stderr


def test_comments_blank_lines_and_frame_command(run_viewer):
    run = run_viewer("# a comment\n\nframe 25   # absolute frame\ndump a.json\nframe 10\ndump b.json\n")
    assert run.dump("a.json")["frame"] == 25
    assert run.dump("b.json")["frame"] == 25  # frame N never goes back


def test_relative_paths_go_into_the_out_dir_and_subdirs_must_exist(run_viewer):
    run = run_viewer("dump x.json\n")
    assert run.exists("x.json")
    bad = run_viewer("dump no/such/dir/x.json\n", expect_rc=1)
    assert "cannot write state dump" in bad.proc.stderr


def test_a_line_too_long_fails_instead_of_running_its_tail(run_viewer):
    # found in review: a cut line ran its tail (here a commented-out quit) as a command
    run = run_viewer("#" + "x" * 2046 + "quit\nwait 10\ndump c.json\n", expect_rc=1)
    assert "script.txt:1: line too long" in run.proc.stderr
    assert not run.exists("c.json")


def test_non_finite_coordinates_are_refused(run_viewer):
    # found in review: nan and inf became INT_MIN pixels and created particles far away
    for bad in ("nan nan", "inf 0", "0 -inf", "1e400 0"):
        run = run_viewer("key C\nclick " + bad + "\n", expect_rc=1)
        assert "script.txt:2: usage: click" in run.proc.stderr


def test_the_command_line_reads_numbers_as_scripts_do(viewer_bin):
    """--energy-guard inf (and nan, 1e999) is refused as a script's numbers are (viewer/parse.c:
    finite numbers only), with exit 2 and the value named; the version before took inf."""
    import subprocess

    for bad in ("inf", "nan", "1e999", "2x"):
        p = subprocess.run([viewer_bin, "--headless", "--frames", "1", "--energy-guard", bad],
                           capture_output=True, text=True)
        assert p.returncode == 2 and f"not {bad}" in p.stderr, (bad, p.stderr)
