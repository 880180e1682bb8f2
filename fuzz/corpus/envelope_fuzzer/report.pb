R
robotsample1@ŠLHÈLP