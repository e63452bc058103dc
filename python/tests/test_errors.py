"""Errors in Python's words: every message that names an option names the keyword a caller
passes (``m=``, ``plant_l=``, ``tf=``), from the package's own functions and from the command
line's run inside it, while the command line keeps its wording."""

import re

import pytest

import sta
from cli_binary import run

# a keyword-bearing error of each kind: (call, the keyword its message must name)
CASES = [
    (lambda: sta.design(l=[1, 1], m=[1], d=1, tf=2), "m="),
    (lambda: sta.simulate(l=[1, 1], m=[1, 2, 3], d=1, tf=2), "m="),
    (lambda: sta.track(l=[1, 1], m=[1], d=1, tf=2), "m="),
    (lambda: sta.min_time(l=10, d=2), "a_max="),
    (lambda: sta.min_time(l=10, d=2, a_max=1e-6), "tf_max"),
    (lambda: sta.min_time(l=[1, 1], m=[1], d=2, a_max=1), "m="),
    (lambda: sta.export(l=10, d=2), "tf="),
    (lambda: sta.export(l=10, d=2, tf=6, no_such_option=1), "no_such_option="),
    (lambda: sta.plot(l=10, d=2, tf=6, out="x.png", plant_m=[1, 2]), "plant_m="),
    (lambda: sta.map(d=(1, 2, 2), l="5:10:2", scan_points=1), "scan_points"),
    (lambda: sta.animate(l=10, d=2, tf=6, out="x.gif", fps=0), "fps"),
]

OPTION = re.compile(r"(?<![\w-])--[a-z]")


@pytest.mark.parametrize("call, keyword", CASES)
def test_every_keyword_error_names_the_keyword_not_the_option(call, keyword, tmp_path,
                                                               monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises((ValueError, sta.NoSolution)) as e:
        call()
    text = str(e.value)
    assert keyword in text, text
    assert not OPTION.search(text), text


def test_the_command_line_keeps_its_options():
    r = run("design", "--l", "1,1", "--m", "1", "--d", "1", "--tf", "2")
    assert r.returncode == 2 and "(--m)" in r.stderr
    r = run("min-time", "--l", "10", "--d", "2")
    assert r.returncode == 2 and "--a-max" in r.stderr


@pytest.mark.parametrize("message, words", [
    ('2 links but 1 values of m: give one per link, 2 (--m)',
     '2 links but 1 values of m: give one per link, 2 (m=)'),
    ('the following required arguments were not provided: --tf <TF>',
     'the following required arguments were not provided: tf='),
    ('invalid plant-l = -1: raise --tf-max or relax',
     'invalid plant_l = -1: raise tf_max= or relax'),
    ("unexpected argument '--foo-bar' found",
     "unexpected argument 'foo_bar=' found"),
    ('x -- y, a--b, 1e--3',
     'x -- y, a--b, 1e--3'),
    ('beyond --tf-max = 1000 s: raise --tf-max',
     'beyond tf_max = 1000 s: raise tf_max='),
    ("invalid value 'x' for '--l <L>'",
     "invalid value 'x' for 'l='"),
])
def test_the_crossing_renames_options_and_leaves_the_rest(message, words):
    assert sta._sta._pythonic(message) == words
