"""Bad input raises auvdive.InputError (unreadable files auvdive.OutputError) with the CLI's message."""

from __future__ import annotations

from pathlib import Path

import pytest

import auvdive
from conftest import SCENARIOS, run_cli

BAD = {
    "unknown-key": ("[timing]\n", "[timing]\nbogus = 1\n"),
    "out-of-range": ("\nh = 0.01\n", "\nh = 0.5\n"),
    "bad-gain": ('kind = "nn-backstepping"', 'kind = "nn-backstepping"\ngains = { k1 = -2.0 }'),
    "bad-basis": ('basis = "paper-69"', 'basis = "paper-70"'),
    "not-toml": ("[timing]\n", "[timing\n"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_file_raises_the_cli_message(cli, tmp_path: Path, case: str) -> None:
    old, new = BAD[case]
    text = (SCENARIOS / "paper.toml").read_text()
    assert old in text
    f = tmp_path / f"{case}.toml"
    f.write_text(text.replace(old, new, 1))
    p = run_cli(cli, ["run", str(f), "--out", str(tmp_path / "out")], cwd=tmp_path)
    assert p.returncode == 2
    cli_message = p.stderr.strip().removeprefix("error: ")
    with pytest.raises(auvdive.InputError) as e:
        auvdive.run(f)
    assert str(e.value) == cli_message
    with pytest.raises(auvdive.InputError) as e2:
        auvdive.Scenario(str(f))
    assert str(e2.value) == cli_message
    assert isinstance(e.value, auvdive.AuvdiveError)
    assert not (tmp_path / "out").exists()


def test_missing_file(cli, tmp_path: Path) -> None:
    p = run_cli(cli, ["run", "no-such-scenario.toml"], cwd=tmp_path)
    assert p.returncode == 2
    with pytest.raises(auvdive.InputError) as e:
        auvdive.run("no-such-scenario.toml")
    assert str(e.value) == p.stderr.strip().removeprefix("error: ")
    assert str(e.value).startswith(
        "no-such-scenario.toml: no such file, and no built-in scenario of that name; (built-in: paper,"
    )


def test_a_directory_is_input_error(cli, tmp_path: Path) -> None:
    # Scenario paths must name regular files (a FIFO or /dev/zero would hang a read): bad
    # input, exit code 2, as in the CLI.
    d = tmp_path / "a-directory.toml"
    d.mkdir()
    p = run_cli(cli, ["run", str(d), "--out", str(tmp_path / "out")], cwd=tmp_path)
    assert p.returncode == 2
    with pytest.raises(auvdive.InputError) as e:
        auvdive.run(d)
    assert str(e.value) == p.stderr.strip().removeprefix("error: ")
    assert str(e.value).endswith("is not a regular file")


def test_unwritable_output_is_ioerror(cli, tmp_path: Path) -> None:
    # An output "directory" that is a file cannot be created: an I/O error (exit code 4).
    # (Tests run as root, so an unreadable input file cannot be made.)
    sweep = tmp_path / "s.toml"
    sweep.write_text(
        f'name = "s"\nbase = "{SCENARIOS / "depth-pid-step.toml"}"\n'
        '[[grid]]\nkey = "initial.z"\nvalues = [10.0]\n'
    )
    out = tmp_path / "a-file"
    out.write_text("")
    p = run_cli(cli, ["sweep", str(sweep), "--out", str(out)], cwd=tmp_path)
    assert p.returncode == 4, p.stderr
    with pytest.raises(auvdive.OutputError) as e:
        auvdive.sweep(sweep, out=out)
    assert str(e.value) == p.stderr.strip().removeprefix("error: ")


def test_text_and_dict_errors_name_the_key() -> None:
    text = (SCENARIOS / "paper.toml").read_text().replace("\nh = 0.01\n", "\nh = -1.0\n")
    with pytest.raises(auvdive.InputError, match=r"^<string>:\d+:\d+: key `timing.h` = -1"):
        auvdive.run(text)
    with pytest.raises(auvdive.InputError, match=r"^<dict>:\d+:\d+: .*unknown field `colour`"):
        auvdive.run({"name": "x", "colour": "red"})
    with pytest.raises(TypeError, match="scenario must be"):
        auvdive.run(3.0)


def test_controller_and_vehicle_errors() -> None:
    with pytest.raises(auvdive.InputError, match=r"key `controller.gains.k1` = -1: must be"):
        auvdive.Controller("nn-backstepping", gains={"k1": -1.0})
    with pytest.raises(auvdive.InputError, match="unknown field `k99`"):
        auvdive.Controller("nn-backstepping", gains={"k99": 1.0})
    with pytest.raises(auvdive.InputError, match="unknown variant `pid`"):
        auvdive.Controller("pid")
    with pytest.raises(auvdive.InputError, match="is not a built-in vehicle"):
        auvdive.Vehicle("remus200")
    with pytest.raises(auvdive.InputError, match="unknown variant `three-dof`"):
        auvdive.Vehicle("remus100", plant="three-dof")


def test_self_referencing_and_deep_values_raise_input_error() -> None:
    # Issue 14 item 2: these recursed without a bound in the converter and crashed Python.
    loop: list = [1.0]
    loop.append(loop)
    cyclic: dict = {"name": "x"}
    cyclic["self"] = cyclic
    deep: list = [1.0]
    for _ in range(15_000):
        deep = [deep]
    for value in (loop, deep):
        with pytest.raises(auvdive.InputError, match="nested deeper than 64 levels"):
            auvdive.dict_to_toml({"environment": {"current_ned": value}})
    with pytest.raises(auvdive.InputError, match="nested deeper than 64 levels"):
        auvdive.dict_to_toml(cyclic)
    with pytest.raises(auvdive.InputError, match="nested deeper than 64 levels"):
        auvdive.run({"name": "x", "vehicle": cyclic})


def test_errors_print_as_auvdive_and_do_not_shadow_builtins() -> None:
    assert auvdive.InputError.__module__ == "auvdive"
    assert auvdive.OutputError.__module__ == "auvdive"
    assert issubclass(auvdive.OutputError, auvdive.AuvdiveError)
    # The old name stays an alias for one release, but `import *` no longer brings it.
    assert auvdive.IOError is auvdive.OutputError
    assert "IOError" not in auvdive.__all__
    with pytest.raises(auvdive.InputError) as e:
        auvdive.run("papr")
    assert "did you mean the built-in scenario `paper`" in str(e.value)
    assert repr(e.value).startswith("InputError(")
    assert e.type.__module__ + "." + e.type.__name__ == "auvdive.InputError"
