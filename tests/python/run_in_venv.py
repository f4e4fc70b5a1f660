"""python_client_venv: the Python client as a user installs it. Makes a fresh venv with Debian's
Python (--system-site-packages, for Debian's grpcio and protobuf: there is no index to get them
from), pip-installs the package into it (the wheel VANTAGE_PYTHON_WHEEL when there is one, else
the staged tree VANTAGE_PYTHON_DIR), and runs the given unittest modules with the venv's Python
from a folder that holds copies of them and nothing else, with no PYTHONPATH: the package can only
come from the venv, and the tests check that it does.

    /usr/bin/python3 run_in_venv.py test_client test_secure
"""

import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(*command, **kwargs):
    print("+ " + " ".join(command), flush=True)
    return subprocess.run(command, check=True, **kwargs)


def main(modules):
    wheel = os.environ.get("VANTAGE_PYTHON_WHEEL")
    tree = os.environ["VANTAGE_PYTHON_DIR"]
    with tempfile.TemporaryDirectory(prefix="vantage-venv-") as folder:
        folder = os.path.realpath(folder)
        venv = os.path.join(folder, "venv")
        run(sys.executable, "-m", "venv", "--system-site-packages", venv)
        python = os.path.join(venv, "bin", "python")
        env = {key: value for key, value in os.environ.items()
               if key not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP")}
        env.update(PYTHONNOUSERSITE="1", PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1")
        if wheel:
            source = wheel
        else:
            # pip builds a folder in place: give it a copy, so the staged tree stays as it is.
            source = os.path.join(folder, "source")
            shutil.copytree(tree, source, ignore=shutil.ignore_patterns(
                "__pycache__", "*.egg-info", "build"))
        run(python, "-m", "pip", "install", "--no-deps", "--no-index", "--no-build-isolation",
            source, env=env, cwd=folder)

        tests = os.path.join(folder, "tests")
        os.mkdir(tests)
        for module in modules:
            shutil.copy(os.path.join(HERE, module + ".py"), tests)
        where = run(python, "-c", "import vantage_client; print(vantage_client.__file__)",
                    env=env, cwd=tests, capture_output=True, text=True).stdout.strip()
        print("vantage_client from " + where, flush=True)
        if not os.path.realpath(where).startswith(venv + os.sep):
            print("vantage_client was not imported from the venv %s but %s" % (venv, where))
            return 1
        env["VANTAGE_CLIENT_EXPECTED_ROOT"] = venv
        return subprocess.run([python, "-m", "unittest", "-v", *modules], env=env,
                              cwd=tests).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["test_client", "test_secure"]))
