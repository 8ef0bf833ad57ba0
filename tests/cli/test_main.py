"""The ``biped9`` command: subcommands, errors as one line and exit code 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_helpers import run_cli

from biped9.cli.main import COMMANDS, build_parser, command_module, main


def _registered(parser: object) -> set[str]:
    return set(parser._subparsers._group_actions[0].choices)  # type: ignore[attr-defined]


def test_every_command_module_registers_itself() -> None:
    for name in COMMANDS:
        module = command_module(name)
        assert callable(module.add_parser) and callable(module.run)
        assert _registered(build_parser(name)) == {name}
    assert _registered(build_parser()) == set(COMMANDS)


@pytest.mark.slow
def test_walk_does_not_import_the_other_commands() -> None:
    # a fresh interpreter: what `biped9 walk` imports before it walks (animate's yourdfpy and
    # trimesh, sweep's pandas cost about 1.4 s)
    code = (
        "import sys; from biped9.cli.main import build_parser; "
        "build_parser('walk').parse_args(['walk', '--steps', '1']); "
        "print(sorted(m for m in ('pandas', 'trimesh', 'yourdfpy', 'biped9.cli.sweep_command', "
        "'biped9.cli.animate_command') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    assert out.stdout.strip() == "[]"


@pytest.mark.slow
def test_library_error_is_one_line_on_stderr(tmp_path: Path) -> None:
    result = run_cli("info", "--params", str(tmp_path / "missing.toml"))
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("biped9: error: cannot read parameter file")
    assert "Traceback" not in result.stderr


def test_bad_parameter_file_names_the_field(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    from biped9.model import nominal_parameters, save_parameters

    save_parameters(nominal_parameters(), path)
    path.write_text(path.read_text().replace("mass = 49.0", "mass = -49.0"))
    code = main(["info", "--params", str(path)])
    assert code == 2


def test_error_via_main(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("not = [toml")
    assert main(["urdf", "--params", str(bad), "--out", str(tmp_path / "out")]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith("biped9: error: ") and "not valid TOML" in captured.err
    assert captured.err.count("\n") == 1
    assert not (tmp_path / "out").exists()  # nothing written


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main([])
    assert exit_info.value.code == 2
    with pytest.raises(SystemExit) as exit_info:
        main(["fly"])
    assert exit_info.value.code == 2
    assert "invalid choice: 'fly'" in capsys.readouterr().err


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.startswith("biped9 ")


def test_keyboard_interrupt(monkeypatch: pytest.MonkeyPatch, capsys) -> None:
    def interrupted(args: object) -> int:
        raise KeyboardInterrupt

    monkeypatch.setattr(command_module("info"), "run", interrupted)
    assert main(["info"]) == 130
    assert "interrupted" in capsys.readouterr().err


@pytest.mark.slow
def test_console_script_is_installed() -> None:
    script = Path(sys.executable).with_name("biped9")
    if not script.exists():
        pytest.skip("no biped9 console script next to this Python")
    result = subprocess.run(
        [str(script), "info"], capture_output=True, text=True, timeout=120, check=False
    )
    assert result.returncode == 0, result.stderr
    assert "total mass: 75.76 kg" in result.stdout


def _help(*command: str) -> str:
    parser = build_parser()
    if not command:
        return parser.format_help()
    subparsers = parser._subparsers._group_actions[0].choices  # type: ignore[union-attr]
    return subparsers[command[0]].format_help()


def test_help_lists_the_exit_codes() -> None:
    text = _help()
    for line in (
        "exit codes:",
        "  0    ",
        "  1    ",
        "  2    bad input",
        "  3    internal error",
        "BIPED9_DEBUG=1",
        "  130  interrupted",
    ):
        assert line in text, line

    def one(command: str) -> str:  # the row of exit code 1, unwrapped
        text = _help(command)
        return " ".join(text[text.index("\n  1    ") : text.index("\n  2    ")].split())

    assert one("walk").startswith("1 it ran, but the robot did not walk: fell")
    assert one("reproduce").startswith("1 it ran, but the nominal robot did not walk")
    assert one("sweep").startswith("1 it ran, but some cases raised")
    assert "  1    " not in _help("info")  # info never exits with 1


def test_reproduce_help_shows_percent_signs_once() -> None:
    text = " ".join(_help("reproduce").split())
    assert "45 % uncertainty" in text and "%%" not in text


@pytest.mark.slow
def test_a_closed_pipe_ends_quietly() -> None:
    """``biped9 info | head -0``: the reader is gone before the first write."""
    read, write = os.pipe()
    os.close(read)
    try:
        result = subprocess.run(
            [sys.executable, "-m", "biped9.cli.main", "info"],
            stdout=write,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        os.close(write)
    assert result.returncode == 141
    assert result.stderr == ""
