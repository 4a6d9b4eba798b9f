"""A reader that closes the pipe early (`sitrobot ... --json | head`) gets no traceback on stderr."""

import subprocess
import sys


def test_closed_stdout_is_not_a_traceback():
    # 400 analyses print ~400 kB, far more than a pipe buffers, to a reader that takes one byte and exits.
    writer = (
        "from sitrobot.cli import main\n"
        "for _ in range(400):\n"
        "    main(['analyze', '--robot', '[[1,2],[3,4]]', '--human', '[[4,3],[2,1]]', '--json'])\n"
    )
    reader = "import sys; sys.stdin.read(1)"
    pipe = subprocess.PIPE
    pipeline = subprocess.Popen([sys.executable, "-c", writer], stdout=pipe, stderr=pipe)
    head = subprocess.run([sys.executable, "-c", reader], stdin=pipeline.stdout, check=True)
    pipeline.stdout.close()
    _, stderr = pipeline.communicate(timeout=60)
    assert head.returncode == 0
    assert b"Traceback" not in stderr, stderr.decode()
