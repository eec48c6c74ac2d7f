from setuptools import Extension, find_packages, setup

PACKAGE = "coquad_model"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    # the RK4 step compiled, bit for bit the Python kernel's (coquad_model/rk4_kernel.c): no
    # contraction into fused multiply-adds, no reordering
    ext_modules=[Extension(PACKAGE + ".rk4_kernel", [PACKAGE + "/rk4_kernel.c"],
                           extra_compile_args=["-O2", "-ffp-contract=off", "-fno-fast-math"],
                           optional=True)],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="coquad maintainers",
    maintainer_email="maintainers@coquad.org",
    description=(
        "Pure-python vehicle model shared by coquad: description, rotations, mass, mixing."
    ),
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
