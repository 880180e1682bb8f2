bh

robotsample1(ˆ0ˆ
L
robotsample9":bid_request.jobs[1] = 'sample9': not a job of the scenario