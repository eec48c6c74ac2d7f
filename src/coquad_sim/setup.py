from setuptools import find_packages, setup

PACKAGE = "coquad_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="coquad maintainers",
    maintainer_email="maintainers@coquad.org",
    description=(
        "Plant simulator of N quadrotors rigidly holding a payload; owns /clock."
    ),
    license="Apache-2.0",
    entry_points={"console_scripts": ["sim = coquad_sim.sim_node:main"]},
)
