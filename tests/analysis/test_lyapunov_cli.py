"""The ``lyapunov`` and ``margins`` subcommands, on ``--plant`` and ``--controller``."""

import pytest

from analysis import cli


def test_margins_certifies(capsys):
    assert cli.main(["margins", "--plant", "1/(s^1.5 + 1)"]) == 0
    out = capsys.readouterr().out
    assert "CERTIFIED" in out and "phase margin 90 deg" in out


def test_margins_refuses_unstable(capsys):
    assert cli.main(["margins", "--plant", "1/(s^2.5 + 1)"]) == 0
    assert "NOT certified" in capsys.readouterr().out


def test_margins_closed_loop_option(capsys):
    assert cli.main(["margins", "--closed-loop", "--plant", "10/(s^3 + 2*s^2 + s)"]) == 0
    out = capsys.readouterr().out
    assert "T = L/(1+L)" in out and "NOT certified" in out


def test_margins_of_a_controller_around_a_plant(capsys):
    # C = 2 + 1/s around 1/(s^1.5 + 1): T = (2 s + 1)/(s^2.5 + s + 2 s + 1)
    assert cli.main(["margins", "--plant", "1/(s^1.5+1)", "--controller", "pid:kp=2,ki=1"]) == 0
    out = capsys.readouterr().out
    assert "L(s) = C(s) P(s)" in out and "CERTIFIED" in out


@pytest.mark.parametrize("argv,match", [
    (["margins", "--plant", "1/(s^1.5 + )"], "argument --plant: plant '1/(s^1.5 + )': expected"),
    (["margins"], "margins needs --plant"),
    (["margins", "--plant", "1/s", "--controller", "pi:kp=1"], "family must be one of"),
])
def test_margins_bad_input_is_a_usage_error(argv, match, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    captured = capsys.readouterr()
    lines = [ln for ln in captured.err.strip().splitlines() if "error:" in ln]
    assert len(lines) == 1 and lines[0].startswith("fopid-uam margins: error: ")
    assert match in lines[0] and "usage:" in captured.err
    assert "Traceback" not in captured.err and captured.out == ""


def test_margins_irrational_orders_name_the_route(capsys):
    assert cli.main(["margins", "--plant", "1/(s^1.4142135623730951 + s + 1)"]) == 0
    assert "exact route not applicable" in capsys.readouterr().out


def test_lyapunov_prints_the_arguments(capsys):
    assert cli.main(["lyapunov"]) == 0
    out = capsys.readouterr().out
    assert "Vdot = -e**2*k_p/(k_d + 1)" in out and "conclusion" in out
    assert out.count("CERTIFIED") == 2


def test_lyapunov_of_a_users_loops(capsys):
    assert cli.main(["lyapunov", "--plant", "1/(s+1)", "--controller", "pid:kp=1,ki=1",
                     "--controller", "fotf:K/(s^0.5+p);K=1,p=2"]) == 0
    out = capsys.readouterr().out
    assert "Vdot" not in out  # the paper's arguments only for the paper's loops
    assert out.count("CERTIFIED") == 2 and "lyapunov route" in out and "lmi route" in out
    assert cli.main(["lyapunov", "--plant", "exp(-0.1*s)/(s+1)", "--controller", "pid:kp=1"]) == 0
    assert "no Lyapunov route" in capsys.readouterr().out
