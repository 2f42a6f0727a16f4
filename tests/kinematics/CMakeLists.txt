# Robot description and kinematics tests (being written)
