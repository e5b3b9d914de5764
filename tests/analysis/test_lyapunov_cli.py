"""The ``lyapunov`` and ``margins`` subcommands."""

from analysis import cli


def test_margins_certifies(capsys):
    assert cli.main(["margins", "1/(s^1.5 + 1)"]) == 0
    out = capsys.readouterr().out
    assert "CERTIFIED" in out and "phase margin 90 deg" in out


def test_margins_refuses_unstable(capsys):
    assert cli.main(["margins", "1/(s^2.5 + 1)"]) == 0
    assert "NOT certified" in capsys.readouterr().out


def test_margins_closed_loop_option(capsys):
    assert cli.main(["margins", "--closed-loop", "10/(s^3 + 2*s^2 + s)"]) == 0
    out = capsys.readouterr().out
    assert "T = G/(1+G)" in out and "NOT certified" in out


def test_margins_parse_error_one_line_no_traceback(capsys):
    assert cli.main(["margins", "1/(s^1.5 + )"]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fopid-uam margins: error: expected")
    assert "Traceback" not in captured.err and captured.out == ""


def test_margins_irrational_orders_name_the_route(capsys):
    assert cli.main(["margins", "1/(s^1.4142135623730951 + s + 1)"]) == 0
    assert "exact route not applicable" in capsys.readouterr().out


def test_lyapunov_prints_the_arguments(capsys):
    assert cli.main(["lyapunov"]) == 0
    out = capsys.readouterr().out
    assert "Vdot = -e**2*k_p/(k_d + 1)" in out and "conclusion" in out
    assert out.count("CERTIFIED") == 2
