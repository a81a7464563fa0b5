"""Copy the top-level rules/, templates/ and docs/ into the package when building a
wheel, so that a non-editable install finds them at run time
(transpiler/resources.py looks in the source tree first, then in the package), and build the
optional compiled number parser, pbrt token scanner and 4x4 product (transpiler/numtext.py falls back to
numpy without them, transpiler/readers/pbrt_tokens.py to its regex, transpiler/transforms.py to numpy's `@`)."""
import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_py import build_py


class BuildWithData(build_py):
    def run(self):
        super().run()
        root = Path(__file__).parent
        dest = Path(self.build_lib) / "transpiler" / "data"
        for name in ("rules", "templates", "schemas", "docs"):
            src = root / name if name != "schemas" else root / "transpiler" / "schemas"
            if src.is_dir():
                target = dest / name
                if target.exists():
                    shutil.rmtree(target)
                shutil.copytree(src, target)


# optional=True: a machine without a C compiler installs the package all the same, on the numpy path.
setup(cmdclass={"build_py": BuildWithData},
      ext_modules=[Extension("transpiler._numtext", ["transpiler/_numtext.c"], optional=True),
                   Extension("transpiler._pbrtscan", ["transpiler/_pbrtscan.c"], optional=True),
                   Extension("transpiler._affine", ["transpiler/_affine.c"], optional=True)])
